# Method 1 on the full reference case (a cluster run; see README "The full case").
extend: [scene.yaml, ../methods/method1.yaml]
run: {output_dir: results/paper_method1}
