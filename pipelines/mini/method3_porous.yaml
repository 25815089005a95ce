# Method 3 on the mini scene with the distributor as a porous zone (../methods/porous_distributor.yaml):
# vibrobed run pipelines/mini/method3_porous.yaml
extend: [scene.yaml, ../methods/method3.yaml, ../methods/porous_distributor.yaml]
run: {output_dir: results/mini_method3_porous}
