# method4o on the slice (scene.yaml; the method's parts in ../methods/method4o.yaml).
extend: [scene.yaml, ../methods/method4o.yaml]
run: {output_dir: results/slice_method4o}
