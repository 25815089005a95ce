# method1o on the slice (scene.yaml; the method's parts in ../methods/method1o.yaml).
extend: [scene.yaml, ../methods/method1o.yaml]
run: {output_dir: results/slice_method1o}
