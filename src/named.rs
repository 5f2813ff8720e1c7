//! Settings named by one word in manifests, on the command line and in database metadata: each
//! enum spells its names once, in its `name` method, and parses through [`parse_named`].

/// A word that names none of a setting's values.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.message())]
pub struct UnknownName {
    /// The word given.
    pub given: String,
    /// The names allowed.
    pub names: Vec<&'static str>,
}

impl UnknownName {
    fn message(&self) -> String {
        let s = &self.given;
        match self.names.split_last() {
            Some((last, [])) => format!("{s:?}: expected {last}"),
            Some((last, rest)) => format!("{s:?}: expected {} or {last}", rest.join(", ")),
            None => format!("{s:?}: nothing to choose from"),
        }
    }
}

/// The value among `all` whose `name` is `s`, or an error that lists the names.
pub(crate) fn parse_named<T: Copy>(
    s: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T, UnknownName> {
    all.iter().copied().find(|&value| name(value) == s).ok_or_else(|| UnknownName {
        given: s.to_string(),
        names: all.iter().map(|&value| name(value)).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Colour {
        Red,
        Green,
        Blue,
    }

    fn name(c: Colour) -> &'static str {
        match c {
            Colour::Red => "red",
            Colour::Green => "green",
            Colour::Blue => "blue",
        }
    }

    /// Each named setting: its names parse back to it, and serde (the manifest) reads the same
    /// names.
    fn round_trips<T>(all: &[T], name: fn(T) -> &'static str)
    where
        T: Copy + PartialEq + std::fmt::Debug + std::str::FromStr<Err = UnknownName>,
        T: for<'de> serde::Deserialize<'de>,
    {
        use serde::de::value::{Error, StrDeserializer};
        for &value in all {
            assert_eq!(name(value).parse::<T>(), Ok(value));
            assert_eq!(T::deserialize(StrDeserializer::<Error>::new(name(value))), Ok(value));
        }
    }

    #[test]
    fn the_settings_names_read_back_on_the_command_line_and_in_manifests() {
        use crate::pipeline::ValidateMode;
        use crate::replan::{Pregrasp, Selection};
        round_trips(&Selection::ALL, Selection::name);
        round_trips(&Pregrasp::ALL, Pregrasp::name);
        round_trips(&ValidateMode::ALL, ValidateMode::name);
        assert_eq!(
            "x".parse::<Pregrasp>().unwrap_err().to_string(),
            "\"x\": expected open, optimised or preshaped"
        );
    }

    #[test]
    fn names_parse_to_their_values_and_others_are_refused_with_the_list() {
        let all = [Colour::Red, Colour::Green, Colour::Blue];
        assert_eq!(parse_named("green", &all, name), Ok(Colour::Green));
        assert_eq!(
            parse_named("Green", &all, name).unwrap_err().to_string(),
            "\"Green\": expected red, green or blue"
        );
        assert_eq!(
            parse_named("x", &all[..2], name).unwrap_err().to_string(),
            "\"x\": expected red or green"
        );
    }
}
