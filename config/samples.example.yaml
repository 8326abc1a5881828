# Two example samples (README: Your own sample). Copy this file to config/samples.yaml,
# which the workflow reads whenever it exists, then: .venv/bin/snakemake --cores 2 samples
samples:
  - name: berea_x_section
    image: ../shared/data/berea/berea_1x400x400.vtk
    pixel_size: 5.345e-6
    window: {origin: [250, 150], size: [94, 94]}
    smoothing_sigma: 3.0e-5
    porosity: 0.577
    periodicity: mirror
    sph_resolutions: [64, 128]
  - name: two_grains
    cell: [1.0e-3, 1.0e-3]
    shapes: [{circle: [2.5e-4, 3.0e-4, 1.5e-4]}, {rectangle: [6.0e-4, 5.0e-4, 8.0e-4, 9.0e-4]}]
