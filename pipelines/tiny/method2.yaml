# Method 2 on the tiny scene: vibrobed run pipelines/tiny/method2.yaml
extend: [scene.yaml, ../methods/method2.yaml]
run: {output_dir: results/tiny_method2}
