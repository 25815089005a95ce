# Method 4 on the full reference case (a cluster run; see README "The full case").
extend: [scene.yaml, ../methods/method4.yaml]
run: {output_dir: results/paper_method4}
