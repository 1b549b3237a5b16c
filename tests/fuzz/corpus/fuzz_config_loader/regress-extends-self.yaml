extends: input.yaml
