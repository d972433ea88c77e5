//! Helpers shared by the command-line tests.

/// Reads a one- or three-channel float EXR as (width, height, values per pixel).
pub fn read_exr(path: &std::path::Path) -> (usize, usize, Vec<Vec<f32>>) {
    use exr::prelude::*;
    let img = read_all_flat_layers_from_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let layer = &img.layer_data[0];
    let (w, h) = (layer.size.width(), layer.size.height());
    // Channels are stored by name (B, G, R): take them as R, G, B (x, y, z), or Y.
    let named = |n: &str| {
        layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == n)
            .map(|c| c.sample_data.values_as_f32().collect::<Vec<f32>>())
    };
    let chans: Vec<Vec<f32>> = ["R", "G", "B", "Y"].iter().filter_map(|n| named(n)).collect();
    let px = (0..w * h).map(|i| chans.iter().map(|c| c[i]).collect()).collect();
    (w, h, px)
}
