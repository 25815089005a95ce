# method2 on the column (scene.yaml; the method's parts in ../methods/method2.yaml).
extend: [scene.yaml, ../methods/method2.yaml]
run: {output_dir: results/column_method2}
