//! Print profiles: `profiles/*.toml`, shipped inside the binary, or any TOML file by path.
//! Every length is in millimetres; every value is checked against its allowed range.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;
use thiserror::Error;

/// The shipped profiles, by name, with their text.
pub const SHIPPED: [(&str, &str); 4] = [
    ("fdm-0.4mm", include_str!("../../profiles/fdm-0.4mm.toml")),
    ("resin", include_str!("../../profiles/resin.toml")),
    ("sls-pa12", include_str!("../../profiles/sls-pa12.toml")),
    ("preview", include_str!("../../profiles/preview.toml")),
];

/// The profile `regmap build` uses when none is given.
pub const DEFAULT_PROFILE: &str = "fdm-0.4mm";

/// How a print is made of bodies (docs/design.md §10). Its names are the profiles' and
/// `--style`'s: `shell`, `solid`, `wire`, `painted`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Style {
    /// The surface thickened both ways, each map face a coloured tile, edges as tubes.
    Shell,
    /// The filled handlebody with a coloured skin and the edge tubes.
    Solid,
    /// Edge tubes and vertex balls only.
    Wire,
    /// The filled handlebody with each face's colour painted on as a skin, edges where colours
    /// meet, vertices as balls of the tube radius: no tubes to crowd where faces are narrow.
    Painted,
}

impl fmt::Display for Style {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Padded, so that tables can align it.
        f.pad(match self {
            Style::Shell => "shell",
            Style::Solid => "solid",
            Style::Wire => "wire",
            Style::Painted => "painted",
        })
    }
}

/// Why a profile could not be loaded.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ProfileError {
    /// The name is neither a shipped profile nor a path to a `.toml` file.
    #[error("no profile named {name:?}; shipped: {}; or give a path to a .toml file", .shipped.join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
        /// The names of the shipped profiles.
        shipped: Vec<String>,
    },
    /// The profile file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The path given.
        file: String,
        /// The system's error.
        message: String,
    },
    /// The file is not valid TOML, or has unknown or missing keys.
    #[error("{file}: {message}")]
    Parse {
        /// The profile's file, as named in errors.
        file: String,
        /// The TOML parser's message.
        message: String,
    },
    /// A value is outside its allowed range.
    #[error("{file}: {key} = {value} is out of range; allowed: {allowed}")]
    Range {
        /// The profile's file, as named in errors.
        file: String,
        /// The key, such as `wire.tube_radius`.
        key: String,
        /// The value found, as text.
        value: String,
        /// The range allowed, in words.
        allowed: String,
    },
}

/// A print profile, as checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// The profile's name, such as `fdm-0.4mm`.
    pub name: String,
    /// A line describing the process and what it prints.
    pub description: String,
    /// The print's size and style.
    pub print: Print,
    /// The thickness of the face tiles.
    pub shell: Shell,
    /// The edge tubes and vertex balls.
    pub wire: Wire,
    /// How finely tubes, balls and the surface are meshed.
    pub tessellation: Tessellation,
    /// How many colours faces may be painted with.
    pub colours: Colours,
    /// What the process can print: the thinnest wall and the smallest feature.
    pub limits: Limits,
    /// Sealed hollows: whether the process prints them, and what `build` does where it does not.
    pub cavities: Cavities,
}

/// The `[print]` table: the print's size, the printer's bed and the style.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Print {
    /// Longest side of the model's bounding box, mm: the size printed at, unless the tubes need
    /// more room (see `bed`).
    pub size: f64,
    /// The printer's build volume along x, y and z, mm. When no layout leaves room for the
    /// tubes at `size`, `build` prints larger, at the smallest size the tubes fit from, if the
    /// print still fits this volume. None (a profile without the key): never larger than `size`.
    #[serde(default)]
    pub bed: Option<[f64; 3]>,
    /// The body style, unless `--style` overrides it.
    pub style: Style,
}

/// The `[shell]` table: the face tiles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shell {
    /// Total tile thickness, mm.
    pub thickness: f64,
}

/// The `[wire]` table: the edge frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wire {
    /// Radius of the edge tubes, mm.
    pub tube_radius: f64,
    /// Radius of the balls at map vertices, mm (at least the tube radius).
    pub ball_radius: f64,
}

/// The `[tessellation]` table: how finely round and curved parts are meshed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tessellation {
    /// Segments around each tube and ball (6–256).
    pub circle_segments: u32,
    /// Cells along each map edge when the surface is built here, for genus 0 and 1 (1–64).
    pub face_subdivision: u32,
}

/// The `[colours]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Colours {
    /// Most colours (filaments) to paint faces with (1–16, the slicers' paint limit).
    pub limit: u32,
}

/// The `[limits]` table: what the process prints reliably.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Thinnest wall the process prints reliably, mm.
    pub min_wall: f64,
    /// Smallest free-standing feature (the wire's diameter), mm.
    pub min_feature: f64,
}

/// What `build` does with a print whose union encloses a sealed cavity its process forbids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CavityPolicy {
    /// Drill escape holes from the outer skin into every cavity, through face tiles.
    Drill,
    /// Print the solid style instead, which has no cavity.
    Solid,
}

/// A cavity policy that is neither `drill` nor `solid`.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("unknown cavity policy `{0}`: expected `drill` or `solid`")]
pub struct UnknownCavityPolicy(pub String);

impl std::str::FromStr for CavityPolicy {
    type Err = UnknownCavityPolicy;
    fn from_str(s: &str) -> Result<CavityPolicy, UnknownCavityPolicy> {
        match s {
            "drill" => Ok(CavityPolicy::Drill),
            "solid" => Ok(CavityPolicy::Solid),
            other => Err(UnknownCavityPolicy(other.to_string())),
        }
    }
}

impl fmt::Display for CavityPolicy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            CavityPolicy::Drill => "drill",
            CavityPolicy::Solid => "solid",
        })
    }
}

/// Sealed cavities: a hollow the print closes all round (the shell style's inside). FDM prints
/// one as it prints air; resin stays liquid in it and the closed hollow sucks at the vat's film
/// (cupping), and powder processes leave it full of powder, so their print services ask for
/// escape holes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cavities {
    /// Whether the process prints a sealed cavity as it is.
    pub sealed_ok: bool,
    /// What to do with a sealed cavity where `sealed_ok` is false.
    pub policy: CavityPolicy,
    /// Smallest diameter of an escape hole the process drains through, mm.
    pub hole_diameter: f64,
    /// Fewest escape holes into each cavity (one lets the content out, a second lets air in).
    pub holes: u32,
}

impl Profile {
    /// A shipped profile by name, or a TOML file by path (anything containing `/` or ending in
    /// `.toml`).
    pub fn load(name_or_path: &str) -> Result<Profile, ProfileError> {
        if let Some((name, text)) = SHIPPED.iter().find(|(n, _)| *n == name_or_path) {
            return Profile::parse(text, &format!("profiles/{name}.toml"));
        }
        if name_or_path.contains('/') || name_or_path.ends_with(".toml") {
            let path = Path::new(name_or_path);
            let text = std::fs::read_to_string(path).map_err(|e| ProfileError::Io {
                file: name_or_path.to_string(),
                message: e.to_string(),
            })?;
            return Profile::parse(&text, name_or_path);
        }
        Err(ProfileError::Unknown {
            name: name_or_path.to_string(),
            shipped: SHIPPED.iter().map(|(n, _)| n.to_string()).collect(),
        })
    }

    /// The default profile, `fdm-0.4mm`.
    pub fn default_profile() -> Profile {
        Profile::load(DEFAULT_PROFILE).expect("the default profile is valid")
    }

    /// Parses and checks a profile; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Profile, ProfileError> {
        let profile: Profile = toml::from_str(text).map_err(|e| ProfileError::Parse {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        profile.check(file)?;
        Ok(profile)
    }

    /// Every range, including those that depend on other keys.
    pub fn check(&self, file: &str) -> Result<(), ProfileError> {
        let range = |key: &str, value: f64, lo: f64, hi: f64, allowed: String| {
            if value.is_finite() && value >= lo && value <= hi {
                Ok(())
            } else {
                Err(ProfileError::Range {
                    file: file.to_string(),
                    key: key.to_string(),
                    value: value.to_string(),
                    allowed,
                })
            }
        };
        let plain = |key: &str, value: f64, lo: f64, hi: f64| {
            range(key, value, lo, hi, format!("{lo} ..= {hi}"))
        };
        plain("print.size", self.print.size, 10.0, 1000.0)?;
        if let Some(bed) = self.print.bed {
            for (axis, side) in ["x", "y", "z"].into_iter().zip(bed) {
                plain(&format!("print.bed.{axis}"), side, 10.0, 2000.0)?;
            }
            let widest = bed.into_iter().fold(0.0, f64::max);
            range(
                "print.size",
                self.print.size,
                10.0,
                widest,
                format!("10 ..= {widest} (the widest side of print.bed)"),
            )?;
        }
        plain("limits.min_wall", self.limits.min_wall, 0.1, 10.0)?;
        plain("limits.min_feature", self.limits.min_feature, 0.1, 10.0)?;
        let wall = self.limits.min_wall.max(0.2);
        range(
            "shell.thickness",
            self.shell.thickness,
            wall,
            20.0,
            format!("{wall} ..= 20 (at least limits.min_wall)"),
        )?;
        let tube_lo = (self.limits.min_feature / 2.0).max(0.1);
        range(
            "wire.tube_radius",
            self.wire.tube_radius,
            tube_lo,
            20.0,
            format!("{tube_lo} ..= 20 (diameter at least limits.min_feature)"),
        )?;
        // Tubes (and a painted print's vertex balls, of the tube radius) must cut the tiles through.
        if self.print.style != Style::Wire && self.wire.tube_radius <= self.shell.thickness / 2.0 {
            return Err(ProfileError::Range {
                file: file.to_string(),
                key: "wire.tube_radius".into(),
                value: self.wire.tube_radius.to_string(),
                allowed: format!(
                    "more than shell.thickness / 2 = {} for the {} style",
                    self.shell.thickness / 2.0,
                    self.print.style
                ),
            });
        }
        range(
            "wire.ball_radius",
            self.wire.ball_radius,
            self.wire.tube_radius,
            30.0,
            format!(
                "{} ..= 30 (at least wire.tube_radius)",
                self.wire.tube_radius
            ),
        )?;
        plain(
            "tessellation.circle_segments",
            self.tessellation.circle_segments as f64,
            6.0,
            256.0,
        )?;
        plain(
            "tessellation.face_subdivision",
            self.tessellation.face_subdivision as f64,
            1.0,
            64.0,
        )?;
        plain("colours.limit", self.colours.limit as f64, 1.0, 16.0)?;
        plain(
            "cavities.hole_diameter",
            self.cavities.hole_diameter,
            1.0,
            20.0,
        )?;
        plain("cavities.holes", self.cavities.holes as f64, 1.0, 8.0)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_profiles_parse_and_meet_their_process_limits() {
        for (name, _) in SHIPPED {
            let p = Profile::load(name).unwrap();
            assert_eq!(p.name, name);
        }
        assert_eq!(Profile::load("fdm-0.4mm").unwrap().limits.min_wall, 0.8);
        let sls = Profile::load("sls-pa12").unwrap();
        assert_eq!((sls.limits.min_wall, sls.limits.min_feature), (0.7, 1.0));
        assert_eq!(Profile::load("resin").unwrap().limits.min_wall, 0.5);
        assert_eq!(Profile::default_profile().name, DEFAULT_PROFILE);
        // FDM prints a closed hollow; resin and powder need escape holes.
        for (name, sealed_ok) in [
            ("fdm-0.4mm", true),
            ("preview", true),
            ("resin", false),
            ("sls-pa12", false),
        ] {
            assert_eq!(
                Profile::load(name).unwrap().cavities.sealed_ok,
                sealed_ok,
                "{name}"
            );
        }
        let resin = Profile::load("resin").unwrap().cavities;
        assert!(resin.holes >= 2 && resin.hole_diameter >= 3.5, "{resin:?}");
        let powder = sls.cavities;
        assert!(
            powder.holes >= 2 && powder.hole_diameter >= 5.0,
            "{powder:?}"
        );
    }

    #[test]
    fn cavity_keys_are_range_checked_and_policies_parse() {
        let e = with("hole_diameter = 3.5", "hole_diameter = 0.2")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("my.toml: cavities.hole_diameter = 0.2 ") && e.ends_with("1 ..= 20"),
            "{e}"
        );
        let e = with("holes = 2", "holes = 0").unwrap_err().to_string();
        assert!(
            e.contains("cavities.holes = 0") && e.contains("1 ..= 8"),
            "{e}"
        );
        let e = with("policy = \"drill\"", "policy = \"fill\"")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("my.toml: ") && e.contains("fill"), "{e}");
        for policy in [CavityPolicy::Drill, CavityPolicy::Solid] {
            assert_eq!(policy.to_string().parse::<CavityPolicy>(), Ok(policy));
        }
        assert!("fill".parse::<CavityPolicy>().is_err());
    }

    fn with(replace: &str, by: &str) -> Result<Profile, ProfileError> {
        let text = SHIPPED[0].1;
        assert!(text.contains(replace), "{replace}");
        Profile::parse(&text.replace(replace, by), "my.toml")
    }

    #[test]
    fn bad_values_name_file_key_and_range() {
        let e = with("thickness = 2.0", "thickness = 0.5").unwrap_err();
        assert_eq!(
            e.to_string(),
            "my.toml: shell.thickness = 0.5 is out of range; allowed: 0.8 ..= 20 (at least \
             limits.min_wall)"
        );
        // Each edit, and what its error must hold: the key = value and the allowed range.
        let bed = "bed = [250.0, 210.0, 220.0]";
        let cases = [
            (
                "size = 100.0",
                "size = 5.0",
                "print.size = 5 ",
                "10 ..= 1000",
            ),
            (
                bed,
                "bed = [250.0, 5.0, 220.0]",
                "print.bed.y = 5 ",
                "10 ..= 2000",
            ),
            (
                bed,
                "bed = [50.0, 50.0, 50.0]",
                "print.size = 100 ",
                "10 ..= 50 (the widest side of print.bed)",
            ),
            (
                "limit = 16",
                "limit = 40",
                "colours.limit = 40 ",
                "1 ..= 16",
            ),
            (
                "tube_radius = 1.6",
                "tube_radius = 0.9",
                "wire.tube_radius = 0.9 ",
                "shell.thickness / 2",
            ),
            (
                "ball_radius = 2.4",
                "ball_radius = 1.0",
                "wire.ball_radius = 1 ",
                "1.6 ..= 30",
            ),
        ];
        for (replace, by, key_value, allowed) in cases {
            let e = with(replace, by).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("my.toml: {key_value}")) && e.contains(allowed),
                "{by}: {e}"
            );
        }
    }

    #[test]
    fn syntax_unknown_keys_and_styles_are_errors_naming_the_file() {
        let e = with("style = \"shell\"", "style = \"lattice\"")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("my.toml: ") && e.contains("lattice"), "{e}");
        let e = with("[limits]", "[limits]\nmin_wal = 1.0")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("my.toml: ") && e.contains("min_wal"), "{e}");
        let e = Profile::load("laser").unwrap_err().to_string();
        assert!(e.contains("fdm-0.4mm, resin, sls-pa12, preview"), "{e}");
        let e = Profile::load("/nonexistent/p.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/nonexistent/p.toml: cannot read"), "{e}");
    }
}
