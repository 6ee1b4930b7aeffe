//! What `design` and `identify` print and write alike: ranges in display units, and the
//! sub-grid's CSV and text tables (the rows are the library's, `tetherdyn_analysis::formats`).

use crate::output::{num, num_sig, short};
use crate::{out, outln};
use anyhow::Result;
use tetherdyn_analysis::short::design::{Parameter, SubGrid, Target};

/// A value in the unit the CLI shows for a parameter (T0 in mN, mbar in kg, L'0 in m/s).
pub fn shown(p: Parameter, si: f64) -> (f64, &'static str) {
    p.shown(si)
}

/// The ranges and the sub-grid's rows as `design` and `identify` write them: the library's.
pub use tetherdyn_analysis::formats::RangesOut;

/// subgrid.csv bytes (the library's format).
pub fn subgrid_csv(sg: &SubGrid) -> Result<Vec<u8>> {
    Ok(tetherdyn_analysis::formats::subgrid_csv(sg)?)
}

/// Prints AD and PFD tables of a sub-grid: T~0 by rows (largest on top, as in the figures),
/// L~'0 by columns; `*` marks a point meeting the target.
pub fn print_subgrid(sg: &SubGrid, target: &Target) -> Result<()> {
    for (name, ad) in [("AD (%)", true), ("PFD (%)", false)] {
        outln!(
            "{name}: rows T~0, columns L~'0; * meets {} >= {} %",
            target.name(),
            short(target.percent())
        )?;
        out!("{:>8} |", "T~0")?;
        for v in &sg.nd_speed {
            out!("{:>7}", num_sig(*v, 3, 3))?;
        }
        outln!()?;
        outln!("{}", "-".repeat(10 + 7 * sg.nd_speed.len()))?;
        for i in (0..sg.nd_tension.len()).rev() {
            out!("{:>8} |", num_sig(sg.nd_tension[i], 3, 3))?;
            for j in 0..sg.nd_speed.len() {
                let p = sg.at(i, j);
                let v = if ad { p.ad } else { p.pfd };
                out!("{:>6}{}", num(v, 1), if p.meets { '*' } else { ' ' })?;
            }
            outln!()?;
        }
        outln!("{:>8}   L~'0", "")?;
    }
    Ok(())
}
