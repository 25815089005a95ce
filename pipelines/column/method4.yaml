# method4 on the column (scene.yaml; the method's parts in ../methods/method4.yaml).
extend: [scene.yaml, ../methods/method4.yaml]
run: {output_dir: results/column_method4}
