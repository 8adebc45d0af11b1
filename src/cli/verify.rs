//! `regmap verify FILE --map NAME`: rebuild the map from a space-model OBJ and prove it.

use super::{CliError, print_json};
use regmap::catalog::Catalogue;
use regmap::tiles::MapGroups;
use regmap::verify::{obj, verify_in_space};
use std::path::PathBuf;

/// Prove from the file alone that a space model carries the named map.
///
/// Reads an OBJ whose triangles are grouped `g face_<i>` and whose map edges are `l` polylines
/// grouped `g edge_<j>`; cuts the surface along the edges into faces, rebuilds vertices, edges and
/// flags with the involutions a (other end), b (next edge around the vertex in the same face
/// corner) and c (other side), and checks every relator of the map, the flag count (2 × order),
/// a single orbit, disk faces and the counts V, E, F. Exit status 0 only if all hold.
///
/// For a chiral map (Cg.i) the relators are its rotations' (x = ca, y = ab) at the flags of one
/// orientation class, the surface oriented by its outward normal: the file must carry the map
/// as named, not its mirror image (Cg.i~), agree with the hand its `# hand` line states, and
/// have no orientation-reversing automorphism.
#[derive(clap::Args)]
pub struct VerifyArgs {
    /// The space model, e.g. output/R7.1/surface.obj.
    file: PathBuf,
    /// The map it should carry, e.g. R7.1 or R3.1'.
    #[arg(long)]
    map: String,
    /// Print the verification as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: VerifyArgs) -> Result<(), CliError> {
    let map = Catalogue::shipped().find(&args.map)?;
    let shown = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::input(format!("cannot read {shown}: {e}")))?;
    let surface = obj::parse(&text, &shown).map_err(|e| CliError::input(e.to_string()))?;
    let groups = MapGroups::build(map).map_err(|e| CliError::failure(e.to_string()))?;
    let expected = groups
        .expected()
        .map_err(|e| CliError::failure(e.to_string()))?;
    let v = verify_in_space(
        &surface.positions,
        &surface.cells,
        surface.hand.as_deref(),
        &expected,
    );
    if args.json {
        print_json(&v)?;
    } else {
        say!(
            "{shown}: V {} E {} F {}, {} flags; faces are disks: {}; relators hold: {}; one orbit: {}",
            v.vertices,
            v.edges,
            v.faces,
            v.flags,
            v.faces_are_disks,
            v.relators_hold,
            v.one_orbit
        )?;
        if let Some(proof) = &v.chiral {
            say!(
                "{shown}: darts {}; carries {} (outward orientation); chiral: {}",
                v.flags / 2,
                proof.carries,
                proof.chiral
            )?;
        }
    }
    if v.is_proof() {
        if !args.json {
            say!("{shown} carries {}: proved", map.name())?;
        }
        Ok(())
    } else {
        Err(CliError::failure(format!(
            "{shown} does not carry {}: {}",
            map.name(),
            v.problems.join("; ")
        )))
    }
}
