obstacles:
  - name: table
    box: [1.0, wide, 0.05]
