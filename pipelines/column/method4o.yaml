# method4o on the column (scene.yaml; the method's parts in ../methods/method4o.yaml).
extend: [scene.yaml, ../methods/method4o.yaml]
run: {output_dir: results/column_method4o}
