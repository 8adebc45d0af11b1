//! Running GAP and libsemigroups on the same presentations (placeholder).
use regmap::catalog::MapEntry;
pub fn time_peer(peer: &str, _entries: &[&MapEntry]) -> Result<f64, String> {
    Err(format!("{peer}: not yet"))
}
