//! What to export and how: the parts (a body, its name and colours) and the options every
//! writer shares (author, organisation, product name, a fixed timestamp unless one is asked
//! for, the IGES mode). Defaults are chosen so output is byte-identical across runs.

use kernel::Body;

/// An RGB colour, each channel in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour {
    pub r: f64,
    pub g: f64,
    pub b: f64,
}

impl Colour {
    pub const fn new(r: f64, g: f64, b: f64) -> Colour {
        Colour { r, g, b }
    }
    /// Whether every channel is finite and in `[0, 1]`.
    pub fn is_valid(&self) -> bool {
        [self.r, self.g, self.b]
            .iter()
            .all(|c| c.is_finite() && (0.0..=1.0).contains(c))
    }
}

/// One solid to write: its product name, the body and optional colours.
#[derive(Clone, Debug)]
pub struct Part<'a> {
    /// The product / part name written to the file (STEP `PRODUCT`, IGES 406 on the 186).
    pub name: String,
    pub body: &'a Body,
    /// A colour for the whole part (faces without their own colour use it).
    pub colour: Option<Colour>,
    /// Per-face colours indexed by `FaceId::index()`; shorter than the face list is allowed.
    pub face_colours: Vec<Option<Colour>>,
}

impl<'a> Part<'a> {
    /// A part with no colours.
    pub fn new(name: impl Into<String>, body: &'a Body) -> Part<'a> {
        Part {
            name: name.into(),
            body,
            colour: None,
            face_colours: Vec::new(),
        }
    }
    /// The colour of face `i` (its own, else the part's).
    pub fn face_colour(&self, i: usize) -> Option<Colour> {
        self.face_colours.get(i).copied().flatten().or(self.colour)
    }
}

/// How IGES represents a solid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IgesMode {
    /// Entity 186 manifold solid B-rep object (514/510/508/504/502): reads as a solid.
    #[default]
    Solid,
    /// Entity 144 trimmed surfaces (142/102) with bit-identical shared boundaries, for readers
    /// without 186; receivers sew them.
    Faces,
}

/// A calendar timestamp (UTC) written into file headers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timestamp {
    pub year: u16,
    pub month: u8,
    pub day: u8,
    pub hour: u8,
    pub minute: u8,
    pub second: u8,
}

impl Timestamp {
    /// The fixed default, so output does not change between runs: 2000-01-01 00:00:00.
    pub const FIXED: Timestamp = Timestamp {
        year: 2000,
        month: 1,
        day: 1,
        hour: 0,
        minute: 0,
        second: 0,
    };

    /// The current UTC time (from the system clock; days-to-civil after H. Hinnant).
    pub fn now_utc() -> Timestamp {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        Timestamp::from_unix(secs)
    }

    /// The UTC calendar time of `secs` seconds after 1970-01-01.
    pub fn from_unix(secs: u64) -> Timestamp {
        let days = (secs / 86_400) as i64;
        let rem = secs % 86_400;
        let z = days + 719_468;
        let era = z.div_euclid(146_097);
        let doe = z - era * 146_097;
        let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
        let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
        let mp = (5 * doy + 2) / 153;
        let day = (doy - (153 * mp + 2) / 5 + 1) as u8;
        let month = if mp < 10 { mp + 3 } else { mp - 9 } as u8;
        let year = (yoe + era * 400 + i64::from(month <= 2)) as u16;
        Timestamp {
            year,
            month,
            day,
            hour: (rem / 3600) as u8,
            minute: (rem / 60 % 60) as u8,
            second: (rem % 60) as u8,
        }
    }

    /// ISO 8601 `YYYY-MM-DDTHH:MM:SS` (STEP header).
    pub fn iso8601(&self) -> String {
        format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }

    /// IGES `YYYYMMDD.HHNNSS` (Global section fields 18 and 25).
    pub fn iges(&self) -> String {
        format!(
            "{:04}{:02}{:02}.{:02}{:02}{:02}",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }
}

/// Options shared by the IGES and STEP writers.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Author written to the header (STEP `FILE_NAME` author, IGES Global field 21).
    pub author: String,
    /// Organisation (STEP `FILE_NAME` organisation, IGES Global field 22).
    pub organisation: String,
    /// A product name for the file as a whole; `None` uses the first part's name.
    pub product: Option<String>,
    /// Header timestamp; default [`Timestamp::FIXED`] so files are byte-identical across runs.
    pub timestamp: Timestamp,
    /// IGES representation (default [`IgesMode::Solid`]).
    pub iges_mode: IgesMode,
    /// Tolerances used to check bodies before writing and written as the files' resolution /
    /// uncertainty (mm).
    pub tolerance: kernel::Tolerance,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            author: String::new(),
            organisation: String::new(),
            product: None,
            timestamp: Timestamp::FIXED,
            iges_mode: IgesMode::Solid,
            tolerance: kernel::Tolerance::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_epoch_days_to_civil() {
        // 1970-01-01 and a leap day, checked against `date -u -d @...`.
        assert_eq!(Timestamp::from_unix(0).iso8601(), "1970-01-01T00:00:00");
        assert_eq!(
            Timestamp::from_unix(951_782_400 + 3_723).iso8601(),
            "2000-02-29T01:02:03"
        );
        assert_eq!(
            Timestamp::from_unix(1_797_117_011).iges(),
            "20261212.231011"
        );
    }
}
