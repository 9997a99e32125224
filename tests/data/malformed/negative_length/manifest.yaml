dataset: minimal
source: {kind: synthetic, generator: none, seed: 1}
species:
  - {id: alpha, name: Alpha test, strain: none}
