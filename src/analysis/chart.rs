//! The order spectrum of an analysis as a chart, drawn by the crate's one
//! chart stack ([`crate::report`]): the first three harmonics of BPFO, BPFI
//! and BSF marked, and the lines the search found significant flagged.
//! `replicate` embeds it in its pages; `analyze --report` writes it.

use super::Analysis;
use crate::bearing::CharacteristicOrders;
use crate::report::{order_spectrum, Frame, OrderFamily, Peak, ReportError, SpectrumChart};

/// Harmonics of each family marked: the three the paper's checks read.
const MARKED_HARMONICS: u32 = 3;

/// The PNG of `a`'s order spectrum titled `title`, with `orders`' families
/// marked.
pub fn spectrum_png(
    a: &Analysis,
    orders: &CharacteristicOrders,
    title: &str,
) -> Result<Vec<u8>, ReportError> {
    let peaks: Vec<Peak> = a
        .faults
        .iter()
        .flat_map(|f| f.harmonics.iter())
        .filter(|h| h.significant)
        .map(|h| Peak {
            order: h.found_order,
            amplitude: h.amplitude,
        })
        .collect();
    let families = [
        ("BPFO", orders.bpfo),
        ("BPFI", orders.bpfi),
        ("BSF", orders.bsf),
    ]
    .into_iter()
    .map(|(name, order)| OrderFamily {
        name: name.into(),
        order,
        harmonics: MARKED_HARMONICS,
    })
    .collect();
    order_spectrum(
        &SpectrumChart {
            frame: Frame::new(
                title,
                "order (multiples of shaft speed)",
                "amplitude of the normalised squared envelope",
            ),
            order_range: Some((0.0, a.signal.max_order)),
            families,
        },
        &a.signal.spectrum.order,
        &a.signal.spectrum.amplitude,
        &peaks,
    )
}
