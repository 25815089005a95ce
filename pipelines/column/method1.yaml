# method1 on the column (scene.yaml; the method's parts in ../methods/method1.yaml).
extend: [scene.yaml, ../methods/method1.yaml]
run: {output_dir: results/column_method1}
