# Method 3 on the tiny scene: vibrobed run pipelines/tiny/method3.yaml
extend: [scene.yaml, ../methods/method3.yaml]
run: {output_dir: results/tiny_method3}
