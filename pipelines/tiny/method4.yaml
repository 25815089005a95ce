# Method 4 on the tiny scene: vibrobed run pipelines/tiny/method4.yaml
extend: [scene.yaml, ../methods/method4.yaml]
run: {output_dir: results/tiny_method4}
