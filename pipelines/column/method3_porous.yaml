# Method 3 on the column with the distributor as a porous zone (../methods/porous_distributor.yaml).
extend: [scene.yaml, ../methods/method3.yaml, ../methods/porous_distributor.yaml]
run: {output_dir: results/column_method3_porous}
