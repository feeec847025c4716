//! File formats: TOML configs, CSV, URDF, SVG plots. Numerics never see these.
