dataset: minimal
source: {kind: synthetic, generator: none, seed: 1}
species:
  - {id: alpha, name: Alpha test, strain: none}
checksums: {alpha/buckling.csv: "sha256:d9298a10d1b0735837dc4bd85dac641b0f3cef27a47e5d53a54f2f3f5b2fcffa"}
