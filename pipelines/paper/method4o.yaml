# Method 4o on the full reference case (a cluster run; see README "The full case").
extend: [scene.yaml, ../methods/method4o.yaml]
run: {output_dir: results/paper_method4o}
