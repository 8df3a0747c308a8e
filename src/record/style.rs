//! Colours shared by every view, so a controller looks the same in 3D, top view and plots.

use crate::optim::OptimizerKind;

/// RGBA colour.
pub type Rgba = [u8; 4];

/// ANFFOPID: orange.
pub const ANFFOPID: Rgba = [255, 127, 14, 255];
/// MCIWO-NN: blue.
pub const MCIWO_NN: Rgba = [31, 119, 180, 255];
/// Plain PID baseline: grey.
pub const PID: Rgba = [140, 140, 140, 255];
/// The reference line: cyan, as in the paper's Figs. 12/14/15.
pub const REFERENCE: Rgba = [0, 200, 220, 255];
/// Terrain boxes: light, translucent grey so feet on the treads stay visible.
pub const TERRAIN: Rgba = [200, 200, 200, 160];

/// Fallback palette for roots and optimisers without a fixed colour (matplotlib "tab10").
const PALETTE: [Rgba; 6] = [
    [214, 39, 40, 255],
    [44, 160, 44, 255],
    [148, 103, 189, 255],
    [140, 86, 75, 255],
    [227, 119, 194, 255],
    [188, 189, 34, 255],
];

/// Colour of a controller root (`anffopid`, `mciwo_nn`, `pid`) or optimiser name.
///
/// Unknown names get a palette colour chosen by a stable hash of the name, so the colour does
/// not depend on the order in which roots are created.
pub fn color_of(name: &str) -> Rgba {
    match name.to_ascii_lowercase().as_str() {
        "anffopid" | "isma" => ANFFOPID,
        "mciwo_nn" | "mciwo" => MCIWO_NN,
        "pid" => PID,
        // The other optimisers of Figs. 7–8, fixed so that no two share a colour.
        "sma" => [44, 160, 44, 255],
        "pso" => [214, 39, 40, 255],
        "ga" => [148, 103, 189, 255],
        "cmaes" => [140, 86, 75, 255],
        other => {
            let hash = other.bytes().fold(0u32, |h, b| h.wrapping_mul(31).wrapping_add(b as u32));
            PALETTE[hash as usize % PALETTE.len()]
        }
    }
}

/// Display label of a root or an optimiser name: the paper's spelling for the known
/// controllers, [`OptimizerKind::label`] for the optimisers (`CMA-ES`).
pub fn label_of(name: &str) -> String {
    match name {
        "anffopid" => "ANFFOPID".to_owned(),
        "mciwo_nn" => "MCIWO-NN".to_owned(),
        other => other.parse::<OptimizerKind>().map_or_else(|_| other.to_uppercase(), |k| k.label().to_owned()),
    }
}

/// A lighter shade of `color` for secondary series (support bounds, planned ZMP).
pub fn lighter(color: Rgba) -> Rgba {
    let mix = |c: u8| ((c as u16 + 2 * 255) / 3) as u8;
    [mix(color[0]), mix(color[1]), mix(color[2]), color[3]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controllers_and_their_optimisers_share_colours() {
        assert_eq!(color_of("anffopid"), color_of("ISMA"));
        assert_eq!(color_of("mciwo_nn"), color_of("MCIWO"));
        assert_ne!(color_of("anffopid"), color_of("mciwo_nn"));
    }

    #[test]
    fn every_optimizer_has_its_own_colour_and_label() {
        let colours: Vec<Rgba> = OptimizerKind::ALL.iter().map(|k| color_of(k.name())).collect();
        for (i, c) in colours.iter().enumerate() {
            assert!(!colours[..i].contains(c), "{} shares a colour", OptimizerKind::ALL[i]);
        }
        assert_eq!(label_of("cmaes"), "CMA-ES");
        assert_eq!(label_of("isma"), "ISMA");
    }

    #[test]
    fn lighter_moves_towards_white() {
        assert_eq!(lighter([0, 255, 30, 255]), [170, 255, 180, 255]);
    }
}
