# Method 4o on the tiny scene: vibrobed run pipelines/tiny/method4o.yaml
extend: [scene.yaml, ../methods/method4o.yaml]
run: {output_dir: results/tiny_method4o}
