robots:
  - base: {xyz: [0, 0, 0]}
