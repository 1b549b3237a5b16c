plant_file: input.yaml
model:
  ms0: 30
plant:
  ms0: 12
