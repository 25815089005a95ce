# method3 on the column (scene.yaml; the method's parts in ../methods/method3.yaml).
extend: [scene.yaml, ../methods/method3.yaml]
run: {output_dir: results/column_method3}
