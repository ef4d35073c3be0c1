//! The few pieces of HTML every page is made of: escaping, the page shell
//! (style, navigation, scripts, all local), tables that sort, and numbers
//! that link to the `report.json` field they came from.

use std::fmt::Write;

use crate::read::Run;

/// `s` with `&`, `<`, `>`, `"` and `'` escaped.
#[must_use]
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A scene id or subject name as a file name (they are `[a-z0-9-]`
/// already; anything else becomes `_`).
#[must_use]
pub fn file_name(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '@' | '+') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One page: its title, how deep it sits below the site's root (0 or 1)
/// and its body.
#[derive(Debug)]
pub struct Page {
    title: String,
    root: &'static str,
    body: String,
    scripts: Vec<String>,
}

impl Page {
    /// A page `depth` folders below the root.
    #[must_use]
    pub fn new(title: &str, depth: usize) -> Self {
        Self {
            title: title.to_owned(),
            root: if depth == 0 { "" } else { "../" },
            body: String::new(),
            scripts: Vec::new(),
        }
    }

    /// The way from this page to the site's root (`""` or `"../"`).
    #[must_use]
    pub fn root(&self) -> &'static str {
        self.root
    }

    /// Add HTML to the body.
    pub fn push(&mut self, html: &str) {
        self.body.push_str(html);
    }

    /// Add a script (a path from the root) after the site's own.
    pub fn script(&mut self, path_from_root: &str) {
        self.scripts.push(format!("{}{path_from_root}", self.root));
    }

    /// The whole document.
    #[must_use]
    pub fn finish(self) -> String {
        let r = self.root;
        let mut out = format!(
            "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{} · caster-validate</title>\n<link rel=\"stylesheet\" href=\"{r}assets/site.css\">\n</head>\n<body>\n\
             <nav><a href=\"{r}index.html\">Overview</a> <a href=\"{r}scenes.html\">Scenes</a> \
             <a href=\"{r}subjects.html\">Subjects</a> <a href=\"{r}figures.html\">Figures</a></nav>\n<main>\n<h1>{}</h1>\n",
            esc(&self.title),
            esc(&self.title)
        );
        out.push_str(&self.body);
        out.push_str("</main>\n");
        let _ = writeln!(out, "<script src=\"{r}assets/site.js\"></script>");
        for s in &self.scripts {
            let _ = writeln!(out, "<script src=\"{s}\"></script>");
        }
        out.push_str("</body>\n</html>\n");
        out
    }
}

/// A number linked to its field: the text is `value` as `format` writes
/// it, `data-ptr` the JSON pointer into `report.json` (the browser test
/// reads the field there and checks the text), the link the site's field
/// page at that pointer.
#[must_use]
pub fn number(root: &str, pointer: &str, value: f64, format: Format) -> String {
    format!(
        "<a class=\"num\" href=\"{root}field.html#{pointer}\" data-ptr=\"{pointer}\"{}>{}</a>",
        format.scale_attr(),
        format.text(value)
    )
}

/// A run's impulse error from its reference, in percent, linked to the
/// engine's impulse; `data-ref-ptr` names the reference it is relative to.
#[must_use]
pub fn error_cell(root: &str, run: &Run) -> String {
    let Some(error) = run.error() else {
        return "—".to_owned();
    };
    let ptr = run.pointer("sim/impulse_n_s");
    let reference = run.pointer("reference/impulse_n_s");
    format!(
        "<a class=\"num\" href=\"{root}field.html#{ptr}\" data-ptr=\"{ptr}\" data-ref-ptr=\"{reference}\" data-scale=\"100\">{}</a>&nbsp;%",
        Format::Fixed(3).text(error * 100.0)
    )
}

/// The cells every table of runs shows: the verdict, the engine's
/// impulse, the reference's, the error from it and the tolerance.
#[must_use]
pub fn run_cells(root: &str, r: &Run) -> [String; 5] {
    [
        verdict(r.passed).to_owned(),
        r.sim_impulse_n_s.map_or("—".to_owned(), |j| {
            number(root, &r.pointer("sim/impulse_n_s"), j, Format::Fixed(4))
        }),
        r.reference.as_ref().map_or("—".to_owned(), |(j, _)| {
            number(
                root,
                &r.pointer("reference/impulse_n_s"),
                *j,
                Format::Fixed(4),
            )
        }),
        error_cell(root, r),
        format!(
            "{}&nbsp;%",
            number(
                root,
                &r.pointer("tolerances/impulse_rel"),
                r.impulse_tolerance,
                Format::Percent(2)
            )
        ),
    ]
}

/// The headings of [`run_cells`].
pub const RUN_HEADINGS: [&str; 5] = [
    "verdict",
    "J engine (N·s)",
    "J reference (N·s)",
    "impulse error",
    "tolerance",
];

/// How a number is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Fixed, this many decimals.
    Fixed(usize),
    /// A percentage of the value (×100), this many decimals.
    Percent(usize),
    /// Scientific, this many decimals of the mantissa.
    Exp(usize),
}

impl Format {
    /// The number's text (the percentage without its sign `%`).
    #[must_use]
    pub fn text(self, value: f64) -> String {
        match self {
            Self::Fixed(d) => format!("{value:.d$}"),
            Self::Percent(d) => format!("{:.d$}", value * 100.0),
            Self::Exp(d) => format!("{value:.d$e}"),
        }
    }

    fn scale_attr(self) -> &'static str {
        match self {
            Self::Percent(_) => " data-scale=\"100\"",
            Self::Fixed(_) | Self::Exp(_) => "",
        }
    }
}

/// A table whose columns sort when their heading is clicked (the site's
/// script); `data-sort` on a cell gives the value it sorts by.
#[derive(Debug, Default)]
pub struct Table {
    head: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these headings (HTML).
    #[must_use]
    pub fn new(head: &[&str]) -> Self {
        Self {
            head: head.iter().map(|h| (*h).to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// Add a row of cells (HTML, each may start with `<td ...>` of its own).
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// The table (`<p>` saying so when it has no rows: no empty tables).
    #[must_use]
    pub fn to_html(&self, empty: &str) -> String {
        if self.rows.is_empty() {
            return format!("<p class=\"empty\">{}</p>\n", esc(empty));
        }
        let mut out = String::from("<table class=\"sortable\">\n<thead><tr>");
        for h in &self.head {
            let _ = write!(out, "<th>{h}</th>");
        }
        out.push_str("</tr></thead>\n<tbody>\n");
        for r in &self.rows {
            out.push_str("<tr>");
            for c in r {
                if c.starts_with("<td") {
                    out.push_str(c);
                } else {
                    let _ = write!(out, "<td>{c}</td>");
                }
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</tbody>\n</table>\n");
        out
    }
}

/// A verdict as a coloured word.
#[must_use]
pub fn verdict(passed: bool) -> &'static str {
    if passed {
        "<span class=\"pass\">pass</span>"
    } else {
        "<span class=\"fail\">FAIL</span>"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_numbers_carry_their_pointer() {
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let n = number(
            "../",
            "/scenes/3/sim/impulse_n_s",
            11.26418,
            Format::Fixed(4),
        );
        assert!(n.contains("data-ptr=\"/scenes/3/sim/impulse_n_s\""), "{n}");
        assert!(n.contains(">11.2642<"), "{n}");
        assert!(
            n.contains("href=\"../field.html#/scenes/3/sim/impulse_n_s\""),
            "{n}"
        );
        let p = number("", "/x", 0.0123, Format::Percent(2));
        assert!(
            p.contains("data-scale=\"100\"") && p.contains(">1.23<"),
            "{p}"
        );
    }

    #[test]
    fn an_empty_table_is_a_sentence_not_a_table() {
        let t = Table::new(&["a"]);
        assert!(!t.to_html("nothing ran").contains("<table"));
    }
}
