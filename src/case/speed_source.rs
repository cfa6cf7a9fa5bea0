//! Where an analysis takes the shaft speed from: one source, or several
//! (each run is then analysed once per source, from one simulation).

use std::fmt;

use serde::de::{self, IntoDeserializer};
use serde::Deserialize;

/// Where the analysis takes the shaft speed from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedSource {
    /// The simulated (true) speed profile.
    True,
    /// Estimated from the vibration alone (tacholess tracker).
    Estimated,
}

impl SpeedSource {
    /// The name used in case files, JSON and reports; a check's name says
    /// "true speed" or "estimated speed".
    pub const fn name(self) -> &'static str {
        match self {
            SpeedSource::True => "true",
            SpeedSource::Estimated => "estimated",
        }
    }
}

/// `[analysis] speed`: `"true"`, or a list such as `["true", "estimated"]`.
/// Never empty; the first is the default source of a check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpeedSources(Vec<SpeedSource>);

impl SpeedSources {
    /// A single source.
    pub fn one(source: SpeedSource) -> Self {
        Self(vec![source])
    }

    /// The sources in the case's order.
    pub fn iter(&self) -> impl Iterator<Item = SpeedSource> + '_ {
        self.0.iter().copied()
    }

    /// The first source: what a check reads when it names none.
    pub fn first(&self) -> SpeedSource {
        self.0[0]
    }

    /// Whether `source` is among them.
    pub fn contains(&self, source: SpeedSource) -> bool {
        self.0.contains(&source)
    }

    /// More than one source (check names then say which they read).
    pub fn is_several(&self) -> bool {
        self.0.len() > 1
    }
}

impl serde::Serialize for SpeedSources {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0.as_slice() {
            [one] => one.serialize(s),
            many => many.serialize(s),
        }
    }
}

impl<'de> serde::Deserialize<'de> for SpeedSources {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> de::Visitor<'de> for Visitor {
            type Value = SpeedSources;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`true`, `estimated`, or a list of them")
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<SpeedSources, E> {
                SpeedSource::deserialize(v.into_deserializer()).map(SpeedSources::one)
            }

            fn visit_seq<A: de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<SpeedSources, A::Error> {
                let mut sources = Vec::new();
                while let Some(s) = seq.next_element::<SpeedSource>()? {
                    if sources.contains(&s) {
                        return Err(de::Error::custom(format!("lists `{}` twice", s.name())));
                    }
                    sources.push(s);
                }
                if sources.is_empty() {
                    return Err(de::Error::custom("names no speed source"));
                }
                Ok(SpeedSources(sources))
            }
        }
        d.deserialize_any(Visitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, serde::Serialize)]
    struct Holder {
        speed: SpeedSources,
    }

    fn parse(text: &str) -> Result<SpeedSources, String> {
        toml::from_str::<Holder>(text)
            .map(|h| h.speed)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn one_source_or_a_list_round_trips() {
        let one = parse("speed = \"true\"").unwrap();
        assert_eq!(one, SpeedSources::one(SpeedSource::True));
        assert!(!one.is_several());
        let two = parse("speed = [\"true\", \"estimated\"]").unwrap();
        assert_eq!(
            two.iter().collect::<Vec<_>>(),
            [SpeedSource::True, SpeedSource::Estimated]
        );
        assert_eq!(two.first(), SpeedSource::True);
        for v in [one, two] {
            let text = toml::to_string(&Holder { speed: v.clone() }).unwrap();
            assert_eq!(parse(&text).unwrap(), v, "{text}");
        }
    }

    #[test]
    fn empty_repeated_and_unknown_lists_are_refused() {
        assert!(parse("speed = []").unwrap_err().contains("no speed source"));
        let twice = parse("speed = [\"true\", \"true\"]").unwrap_err();
        assert!(twice.contains("twice"), "{twice}");
        let unknown = parse("speed = \"tacho\"").unwrap_err();
        assert!(
            unknown.contains("tacho") && unknown.contains("estimated"),
            "{unknown}"
        );
    }
}
