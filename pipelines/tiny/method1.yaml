# Method 1 on the tiny scene: vibrobed run pipelines/tiny/method1.yaml
extend: [scene.yaml, ../methods/method1.yaml]
run: {output_dir: results/tiny_method1}
