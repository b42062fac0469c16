//! A small element tree of an XML document (names without their namespace prefix, attributes,
//! text), for COLLADA's cross-referenced libraries.

use quick_xml::events::Event;
use quick_xml::reader::Reader;

/// An element: its local name, attributes and children; `text` is its character data.
#[derive(Debug, Default)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) attributes: Vec<(String, String)>,
    pub(crate) children: Vec<Element>,
    pub(crate) text: String,
}

impl Element {
    pub(crate) fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The children named `name`.
    pub(crate) fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub(crate) fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Calls `visit` on this element and every element below it.
    pub(crate) fn walk<'a>(&'a self, visit: &mut impl FnMut(&'a Element)) {
        visit(self);
        for c in &self.children {
            c.walk(visit);
        }
    }
}

fn local(name: &[u8]) -> String {
    let name = String::from_utf8_lossy(name);
    name.rsplit(':').next().unwrap_or("").to_string()
}

/// The root element of `text`.
pub(crate) fn parse(text: &str) -> Result<Element, String> {
    let mut reader = Reader::from_str(text);
    let mut stack: Vec<Element> = vec![Element::default()];
    let bad = |e: &dyn std::fmt::Display| format!("not well-formed XML: {e}");
    let open = |e: &quick_xml::events::BytesStart<'_>| -> Result<Element, String> {
        let mut attributes = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|e| bad(&e))?;
            let value = a.unescape_value().map_err(|e| bad(&e))?;
            attributes.push((local(a.key.as_ref()), value.into_owned()));
        }
        Ok(Element {
            name: local(e.name().as_ref()),
            attributes,
            ..Element::default()
        })
    };
    loop {
        let at = reader.buffer_position();
        let bad_at = |e: &dyn std::fmt::Display| format!("not well-formed XML at byte {at}: {e}");
        let event = reader.read_event().map_err(|e| bad_at(&e))?;
        match event {
            Event::Start(e) => stack.push(open(&e)?),
            Event::Empty(e) => {
                let element = open(&e)?;
                stack
                    .last_mut()
                    .expect("the document")
                    .children
                    .push(element);
            }
            Event::End(_) => {
                let done = stack.pop().expect("an open element");
                let parent = stack
                    .last_mut()
                    .ok_or_else(|| bad_at(&"an end tag too many"))?;
                parent.children.push(done);
            }
            Event::Text(t) => {
                let text = t.decode().map_err(|e| bad_at(&e))?;
                stack.last_mut().expect("the document").text.push_str(&text);
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let mut document = stack.pop().expect("the document");
    if !stack.is_empty() {
        return Err("not well-formed XML: the document ends inside an element".into());
    }
    document
        .children
        .pop()
        .ok_or_else(|| "not XML: the document has no element".to_string())
}
