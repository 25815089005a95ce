# method1o on the column (scene.yaml; the method's parts in ../methods/method1o.yaml).
extend: [scene.yaml, ../methods/method1o.yaml]
run: {output_dir: results/column_method1o}
