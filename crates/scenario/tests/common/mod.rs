//! What the integration test files share: the error of a scenario's text.

use mobman_scenario::Scenario;

/// The error of building `text`'s simulation (or of reading it).
pub fn error(text: &str) -> String {
    match Scenario::parse(text) {
        Err(e) => e.to_string(),
        Ok(s) => match s.simulation() {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{text:?} was accepted"),
        },
    }
}

/// Asserts that the error of `text` holds every part of `expected`.
pub fn assert_error(text: &str, expected: &[&str]) {
    let message = error(text);
    for part in expected {
        assert!(message.contains(part), "missing {part:?} in: {message}");
    }
}
