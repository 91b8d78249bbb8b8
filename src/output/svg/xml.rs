/// An element: its name, its attributes in order, its child elements and its text (entities
/// decoded, child text excluded).
#[derive(Debug)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub text: String,
}

impl Element {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_str())
    }

    /// This element and all below it named `name`, in document order.
    pub fn descendants<'a>(&'a self, name: &str) -> Vec<&'a Element> {
        let mut found = Vec::new();
        self.collect(name, &mut found);
        found
    }

    fn collect<'a>(&'a self, name: &str, found: &mut Vec<&'a Element>) {
        if self.name == name {
            found.push(self);
        }
        for child in &self.children {
            child.collect(name, found);
        }
    }

    /// All text of this element and below it.
    pub fn all_text(&self) -> String {
        let mut text = self.text.clone();
        for child in &self.children {
            text.push_str(&child.all_text());
        }
        text
    }
}

struct Reader<'a> {
    text: &'a str,
    at: usize,
}

pub fn parse(text: &str) -> Result<Element, String> {
    let mut reader = Reader { text, at: 0 };
    if reader.rest().starts_with("<?xml") {
        reader.skip_past("?>")?;
    }
    reader.skip_misc()?;
    let root = reader.element()?;
    reader.skip_misc()?;
    if reader.at != text.len() {
        return Err(format!("content after the root element at byte {}", reader.at));
    }
    Ok(root)
}

impl Reader<'_> {
    fn rest(&self) -> &str {
        &self.text[self.at..]
    }

    fn skip_past(&mut self, end: &str) -> Result<(), String> {
        let found = self
            .rest()
            .find(end)
            .ok_or_else(|| format!("no {end:?} after byte {}", self.at))?;
        self.at += found + end.len();
        Ok(())
    }

    fn skip_whitespace(&mut self) {
        let rest = self.rest();
        self.at += rest.len() - rest.trim_start().len();
    }

    /// Whitespace and comments.
    fn skip_misc(&mut self) -> Result<(), String> {
        loop {
            self.skip_whitespace();
            if self.rest().starts_with("<!--") {
                self.comment()?;
            } else {
                return Ok(());
            }
        }
    }

    fn comment(&mut self) -> Result<(), String> {
        let start = self.at + 4;
        self.at = start;
        self.skip_past("-->")?;
        if self.text[start..self.at - 3].contains("--") {
            return Err(format!("\"--\" inside a comment at byte {start}"));
        }
        Ok(())
    }

    fn name(&mut self) -> Result<String, String> {
        let rest = self.rest();
        let length = rest
            .char_indices()
            .find(|&(i, c)| !(c.is_alphanumeric() || c == '_' || c == ':' || (i > 0 && (c == '-' || c == '.'))))
            .map_or(rest.len(), |(i, _)| i);
        if length == 0 || rest.starts_with(|c: char| c.is_ascii_digit()) {
            return Err(format!("a name expected at byte {}", self.at));
        }
        let name = rest[..length].to_string();
        self.at += length;
        Ok(name)
    }

    fn element(&mut self) -> Result<Element, String> {
        if !self.rest().starts_with('<') {
            return Err(format!("'<' expected at byte {}", self.at));
        }
        self.at += 1;
        let name = self.name()?;
        let mut element = Element {
            name,
            attributes: Vec::new(),
            children: Vec::new(),
            text: String::new(),
        };
        loop {
            let before = self.at;
            self.skip_whitespace();
            if self.rest().starts_with("/>") {
                self.at += 2;
                return Ok(element);
            }
            if self.rest().starts_with('>') {
                self.at += 1;
                break;
            }
            if self.at == before {
                return Err(format!("space expected before an attribute at byte {}", self.at));
            }
            let key = self.name()?;
            self.skip_whitespace();
            if !self.rest().starts_with('=') {
                return Err(format!("'=' expected at byte {}", self.at));
            }
            self.at += 1;
            self.skip_whitespace();
            let quote = self.rest().chars().next().filter(|&c| c == '"' || c == '\'');
            let quote = quote.ok_or_else(|| format!("quoted value expected at byte {}", self.at))?;
            self.at += 1;
            let end = self.rest().find(quote).ok_or("unterminated attribute value")?;
            let raw = &self.rest()[..end];
            if raw.contains('<') {
                return Err(format!("'<' in attribute {key}"));
            }
            let value = decode(raw)?;
            self.at += end + 1;
            if element.attribute(&key).is_some() {
                return Err(format!("attribute {key} twice in <{}>", element.name));
            }
            element.attributes.push((key, value));
        }
        loop {
            let end = self
                .rest()
                .find('<')
                .ok_or_else(|| format!("</{}> missing", element.name))?;
            element.text.push_str(&decode(&self.rest()[..end])?);
            self.at += end;
            if self.rest().starts_with("</") {
                self.at += 2;
                let name = self.name()?;
                self.skip_whitespace();
                if name != element.name || !self.rest().starts_with('>') {
                    return Err(format!("<{}> closed by </{name}> at byte {}", element.name, self.at));
                }
                self.at += 1;
                return Ok(element);
            } else if self.rest().starts_with("<!--") {
                self.comment()?;
            } else {
                element.children.push(self.element()?);
            }
        }
    }
}

fn decode(raw: &str) -> Result<String, String> {
    let mut text = String::with_capacity(raw.len());
    let mut rest = raw;
    while let Some(start) = rest.find('&') {
        text.push_str(&rest[..start]);
        let end = rest[start..]
            .find(';')
            .ok_or_else(|| format!("unterminated entity in {raw:?}"))?
            + start;
        let entity = &rest[start + 1..end];
        let character = match entity {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code = if let Some(hex) = entity.strip_prefix("#x") {
                    u32::from_str_radix(hex, 16).ok()
                } else {
                    entity.strip_prefix('#').and_then(|decimal| decimal.parse().ok())
                };
                code.and_then(char::from_u32)
                    .ok_or_else(|| format!("unknown entity &{entity};"))?
            }
        };
        text.push(character);
        rest = &rest[end + 1..];
    }
    text.push_str(rest);
    if text
        .chars()
        .any(|c| (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r'))
    {
        return Err("a control character".to_string());
    }
    Ok(text)
}

#[test]
fn the_reader_rejects_what_is_not_well_formed() {
    for bad in [
        "<a>",
        "<a></b>",
        "<a><b></a></b>",
        "<a x=1/>",
        "<a x=\"1\" x=\"2\"/>",
        "<a>&nope;</a>",
        "<a>x & y</a>",
        "<a/><b/>",
        "<a><!-- a -- b --></a>",
        "<a x=\"<\"/>",
    ] {
        assert!(parse(bad).is_err(), "{bad:?} accepted");
    }
    let good = parse("<?xml version=\"1.0\"?>\n<a k='v &amp; w'><!-- c --><b/>t&lt;</a>\n").unwrap();
    assert_eq!(good.attribute("k"), Some("v & w"));
    assert_eq!(good.children.len(), 1);
    assert_eq!(good.text, "t<");
}
