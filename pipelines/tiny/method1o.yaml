# Method 1o on the tiny scene: vibrobed run pipelines/tiny/method1o.yaml
extend: [scene.yaml, ../methods/method1o.yaml]
run: {output_dir: results/tiny_method1o}
