//! The figure models of the paper, shared by the benches (`#[path]` included, not a bench).

/// The figure models of the paper: volume, K, the paper's level.
pub const FIGURES: [(&str, usize, usize); 13] = [
    ("fig_13_results_smooth/AngryBird/AngryBird_7x8x6_E1.vol", 5, 10),
    ("fig_13_results_smooth/Moai/Moai_8x6x9_E1.vol", 3, 7),
    ("fig_13_results_smooth/Owl/Owl_5x5x5_E1.vol", 3, 7),
    ("fig_13_results_smooth/Pumpkin/Pumpkin_9x9x9_E1.vol", 5, 9),
    ("fig_13_results_smooth/Squirrel/Squirrel_6x9x8_E1.vol", 3, 10),
    ("fig_13_results_voxelized/Bunny/Bunny_11x10x8.vol", 5, 7),
    ("fig_13_results_voxelized/CubeWeird/CubeWeird_6x6x6.vol", 3, 9),
    ("fig_13_results_voxelized/Mario/Mario_12x16x4.vol", 4, 8),
    ("fig_13_results_voxelized/Shelf/Shelf_9x9x4.vol", 3, 15),
    ("fig_13_results_voxelized/Spider/Spider_12x13x6.vol", 4, 8),
    ("fig_14_fabrication/Airplane/Airplane_14x6x17.vol", 5, 10),
    ("fig_14_fabrication/Cow/Cow_4x7x8_E1.vol", 4, 6),
    ("fig_14_fabrication/Sofa/Sofa_7x8x6.vol", 4, 8),
];
