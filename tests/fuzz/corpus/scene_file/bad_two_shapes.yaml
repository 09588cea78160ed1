obstacles:
  - {name: thing, box: [1, 1, 1], sphere: {radius: 1}}
