//! Loading a scenario file: TOML text to a validated [`Scenario`].
//!
//! A user file says only what differs from the defaults. Loading goes:
//!
//! 1. parse the text with `toml_edit`, which keeps the position of every key and
//!    value (syntax errors are reported here, with their line);
//! 2. refuse `nan` and `inf` anywhere (valid TOML floats, never a valid scenario
//!    value);
//! 3. deep-merge the user's tables onto the serialized defaults
//!    ([`defaults_table`]): `plant` onto `PlatformParams::paper(FrictionModel::Static)`,
//!    `sensors` onto `SensorParams::default()`, `initial` and `simulation` onto theirs.
//!    Tables with a `kind` tag (`base_motion`, `open_loop.azimuth`,
//!    `open_loop.elevation`) are taken from the user whole ([`REPLACED_WHOLE`]):
//!    merging the fields of one kind into another would make no sense;
//! 4. deserialize the merged document strictly (every struct denies unknown fields),
//!    tracking the field path of a failure with `serde_path_to_error`;
//! 5. a file that names no `simulation.step_s` gets the step its plant and
//!    rate need (`SimulationSettings::default_step_s`: one step per sample for
//!    rigid axes);
//! 6. run [`Scenario::validate`] (every table, `[control]` included).
//!
//! Steps 1, 2 and 4 are [`Source`], which campaign files reuse.
//!
//! Every failure is mapped back to the user's text: the field path is looked up in
//! the `toml_edit` document to find its line and column, and the value is quoted as
//! written.
//!
//! Adding a table (e.g. `control`): give it a default in [`defaults_table`] if it has
//! one, and list its tagged sub-tables in [`REPLACED_WHOLE`]; the error mapping needs
//! nothing new.

use std::ops::Range;
use std::path::Path;

use azel_plant::{FrictionModel, PlatformParams, SensorParams};
use toml_edit::{Array, ArrayOfTables, InlineTable, Item, Table, Value};

use super::error::{InputError, InputErrorKind, Location, ScenarioError};
use super::schema::{InitialState, Scenario, SimulationSettings};
use super::validate::FieldError;

/// Field paths whose tables are taken from the user whole, not merged onto a default
/// (tagged enums: their fields depend on `kind`).
pub const REPLACED_WHOLE: &[&str] = &["base_motion", "open_loop.azimuth", "open_loop.elevation"];

/// Fields that scenario files used to have, with what replaces them (the
/// loader names the replacement instead of guessing a near spelling).
pub const REMOVED_FIELDS: &[(&str, &str)] = &[(
    "control.targets.sample_time_s",
    "no such field: the design samples at simulation.control_rate_hz (and applies each \
     command simulation.computation_delay_s after the sample), the same timing the \
     simulator runs",
)];

/// Reads and loads a scenario file (see [`load_str`]); the error names the path.
pub fn load_file(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let dir = path.parent().unwrap_or(Path::new(""));
    load_str_in(
        &text,
        &path.display().to_string(),
        super::base_log::Origin::Folder(dir),
    )
}

/// Loads a scenario from TOML text: fills the defaults, deserializes strictly and
/// validates. `origin` names the text in messages (a file path, `builtin:<name>`).
///
/// A CSV base motion's `file` is read relative to the current folder, or for an
/// origin `builtin:NAME` among the files built in beside that scenario
/// ([`super::base_log`]).
pub fn load_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    let builtin = origin
        .strip_prefix("builtin:")
        .and_then(super::builtin::builtin)
        .map(|b| b.path);
    let from = builtin.map_or(
        super::base_log::Origin::Text,
        super::base_log::Origin::Builtin,
    );
    load_str_in(text, origin, from)
}

/// As [`load_str`], with the place a CSV base motion's `file` is relative to.
pub fn load_str_in(
    text: &str,
    origin: &str,
    from: super::base_log::Origin<'_>,
) -> Result<Scenario, ScenarioError> {
    let src = Source::parse(text, origin).map_err(ScenarioError::Input)?;
    let mut merged = defaults_table();
    merge(&mut merged, src.user.clone(), "");
    let mut scenario: Scenario = src
        .deserialize_table(merged)
        .map_err(ScenarioError::Input)?;
    let names_step = src
        .user
        .get("simulation")
        .and_then(toml::Value::as_table)
        .is_some_and(|t| t.contains_key("step_s"));
    if !names_step {
        scenario.simulation.step_s = scenario.simulation.default_step_s(&scenario.plant);
    }
    scenario
        .validate()
        .map_err(|e| ScenarioError::Input(src.field_error(&e)))?;
    super::base_log::attach(&mut scenario, &src, from)?;
    Ok(scenario)
}

/// A TOML input parsed with the position of every key and value, so that any
/// problem found later, by serde or by a semantic check, is reported at its line:
/// the loader of every input file (scenarios here, campaigns in `azel-campaign`).
///
/// ```
/// use azel_scenario::load::Source;
/// #[derive(serde::Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct Settings { runs: u64 }
/// let src = Source::parse("runs = -5\n", "c.toml").unwrap();
/// let e = src.deserialize::<Settings>().err().unwrap();
/// assert_eq!(e.field, "runs");
/// assert!(e.to_string().starts_with("c.toml:1:8: runs = -5:"), "{e}");
/// ```
pub struct Source<'a> {
    ctx: Ctx<'a>,
    doc: toml_edit::Document<&'a str>,
    user: toml::Table,
}

impl<'a> Source<'a> {
    /// Parses `text` (named `origin` in messages); refuses syntax errors and `nan`
    /// or `inf` anywhere.
    ///
    /// # Errors
    /// The located syntax or non-finite error.
    pub fn parse(text: &'a str, origin: &'a str) -> Result<Self, Box<InputError>> {
        let ctx = Ctx { text, origin };
        let doc =
            toml_edit::Document::parse(text).map_err(|e| ctx.syntax(e.message(), e.span()))?;
        refuse_non_finite(&ctx, doc.as_table())?;
        let user: toml::Table =
            toml::from_str(text).map_err(|e| ctx.syntax(e.message(), e.span()))?;
        Ok(Source { ctx, doc, user })
    }

    /// Deserializes the text strictly into `T` (every failure located: unknown
    /// fields with the nearest name, wrong types, missing fields).
    ///
    /// # Errors
    /// The located input error.
    pub fn deserialize<T: serde::de::DeserializeOwned>(&self) -> Result<T, Box<InputError>> {
        self.deserialize_table(self.user.clone())
    }

    /// Deserializes `table` (the text, possibly merged onto defaults) into `T`,
    /// locating failures in the text.
    fn deserialize_table<T: serde::de::DeserializeOwned>(
        &self,
        table: toml::Table,
    ) -> Result<T, Box<InputError>> {
        serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let path = e.path().to_string();
            self.ctx
                .deserialize_error(&self.doc, &path, e.inner().message())
        })
    }

    /// A semantic error at a field, located in the text (the value as written
    /// replaces the formatted one when the user wrote the field).
    pub fn field_error(&self, e: &FieldError) -> Box<InputError> {
        self.error(
            InputErrorKind::OutOfRange,
            &e.field,
            Some(e.value.clone()),
            e.allowed.clone(),
            None,
        )
    }

    /// An error of any kind at `field` (a dotted path, `a.b[2].c`), located in the
    /// text at the deepest part of the path the user wrote.
    pub fn error(
        &self,
        kind: InputErrorKind,
        field: &str,
        value: Option<String>,
        allowed: String,
        suggestion: Option<String>,
    ) -> Box<InputError> {
        self.ctx.at_field(
            &self.doc,
            kind,
            field,
            value,
            String::new(),
            allowed,
            suggestion,
        )
    }
}

impl Scenario {
    /// The scenario as TOML with every field written out (what
    /// `azel scenarios show NAME --resolved` prints); [`load_str`] of the text gives
    /// the same scenario back.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }
}

/// The defaults a user file is merged onto, as a TOML table: `plant`, `sensors`,
/// `base_motion` (`kind = "none"`), `initial` and `simulation`.
pub fn defaults_table() -> toml::Table {
    fn value<T: serde::Serialize>(v: T) -> toml::Value {
        // The defaults are fixed structs of numbers; serializing them cannot fail
        // (the test `defaults_serialize` runs this).
        toml::Value::try_from(v).expect("scenario defaults serialize to TOML")
    }
    let mut t = toml::Table::new();
    t.insert(
        "plant".into(),
        value(PlatformParams::paper(FrictionModel::Static)),
    );
    t.insert("sensors".into(), value(SensorParams::default()));
    t.insert(
        "base_motion".into(),
        value(azel_plant::BaseMotion::default()),
    );
    t.insert("initial".into(), value(InitialState::default()));
    t.insert("simulation".into(), value(SimulationSettings::default()));
    t
}

/// Merges `user` onto `base` recursively (tables merge key by key, anything else
/// replaces), except at [`REPLACED_WHOLE`] paths.
fn merge(base: &mut toml::Table, user: toml::Table, path: &str) {
    for (k, v) in user {
        let p = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(u))
                if !REPLACED_WHOLE.contains(&p.as_str()) =>
            {
                merge(b, u, &p)
            }
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// One step of a field path.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

/// Parses `a.b[2][0].c` (the format of `serde_path_to_error` and of
/// [`super::FieldError`]); `.` alone is the root.
fn parse_path(path: &str) -> Vec<Seg> {
    let mut segs = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if !key.is_empty() {
            segs.push(Seg::Key(key.to_string()));
        }
        while !rest.is_empty() {
            let (idx, after) = rest.split_once(']').unwrap_or((rest, ""));
            match idx.parse() {
                Ok(i) => segs.push(Seg::Index(i)),
                Err(_) => segs.push(Seg::Key(idx.to_string())),
            }
            rest = after.strip_prefix('[').unwrap_or(after);
        }
    }
    segs
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() || path == "." {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// A node of the user's document.
#[derive(Clone, Copy)]
enum Node<'a> {
    Table(&'a Table),
    Inline(&'a InlineTable),
    Array(&'a Array),
    Tables(&'a ArrayOfTables),
    Value(&'a Value),
    None,
}

impl<'a> Node<'a> {
    fn of_item(item: &'a Item) -> Self {
        match item {
            Item::Table(t) => Node::Table(t),
            Item::ArrayOfTables(a) => Node::Tables(a),
            Item::Value(v) => Node::of_value(v),
            Item::None => Node::None,
        }
    }

    fn of_value(v: &'a Value) -> Self {
        match v {
            Value::InlineTable(t) => Node::Inline(t),
            Value::Array(a) => Node::Array(a),
            v => Node::Value(v),
        }
    }

    fn span(&self) -> Option<Range<usize>> {
        match self {
            Node::Table(t) => t.span(),
            Node::Inline(t) => t.span(),
            Node::Array(a) => a.span(),
            Node::Tables(a) => a.span(),
            Node::Value(v) => v.span(),
            Node::None => None,
        }
    }

    /// The child at `seg` and the span of its key, if any.
    fn child(&self, seg: &Seg) -> Option<(Node<'a>, Option<Range<usize>>)> {
        match (self, seg) {
            (Node::Table(t), Seg::Key(k)) => t
                .get_key_value(k)
                .map(|(key, item)| (Node::of_item(item), key.span())),
            (Node::Inline(t), Seg::Key(k)) => t
                .get_key_value(k)
                .map(|(key, item)| (Node::of_item(item), key.span())),
            (Node::Array(a), Seg::Index(i)) => a.get(*i).map(|v| (Node::of_value(v), None)),
            (Node::Tables(a), Seg::Index(i)) => a.get(*i).map(|t| (Node::Table(t), None)),
            _ => None,
        }
    }
}

/// Where a field path is in the user's document.
struct Found {
    /// Span of the deepest key (or array element) of the path the user wrote.
    key: Option<Range<usize>>,
    /// Span of the value, when the whole path was found and is a plain value.
    value: Option<Range<usize>>,
    /// Whether the whole path is in the user's file.
    complete: bool,
}

fn locate(root: &Table, path: &str) -> Found {
    let mut node = Node::Table(root);
    let mut key = None;
    let segs = parse_path(path);
    for seg in &segs {
        match node.child(seg) {
            Some((child, k)) => {
                key = k.or_else(|| child.span()).or(key);
                node = child;
            }
            None => {
                return Found {
                    key,
                    value: None,
                    complete: false,
                };
            }
        }
    }
    Found {
        key,
        value: match node {
            Node::Table(_) | Node::Tables(_) | Node::None => None,
            n => n.span(),
        },
        complete: true,
    }
}

/// The text and its name, for building errors.
struct Ctx<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Ctx<'_> {
    fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let before = self.text.get(..offset).unwrap_or(self.text);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = self
            .text
            .get(line_start..offset)
            .map_or(1, |s| s.chars().count() + 1);
        Location { line, column }
    }

    /// The line containing `span` with `^` under the span (clipped to the line).
    fn snippet(&self, span: &Range<usize>) -> Option<String> {
        let start = span.start.min(self.text.len());
        let line_start = self.text.get(..start)?.rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.text[line_start..]
            .find('\n')
            .map_or(self.text.len(), |i| line_start + i);
        let line = self.text[line_start..line_end].trim_end_matches('\r');
        let loc = self.location(start);
        let end = span.end.clamp(start, line_end);
        let width = self
            .text
            .get(start..end)
            .map_or(1, |s| s.chars().count())
            .max(1);
        let number = loc.line.to_string();
        let pad = " ".repeat(number.len());
        Some(format!(
            "{pad} |\n{number} | {line}\n{pad} | {}{}",
            " ".repeat(loc.column - 1),
            "^".repeat(width)
        ))
    }

    fn syntax(&self, message: &str, span: Option<Range<usize>>) -> Box<InputError> {
        Box::new(InputError {
            origin: self.origin.to_string(),
            kind: InputErrorKind::Syntax,
            location: span.as_ref().map(|s| self.location(s.start)),
            field: String::new(),
            value: None,
            problem: format!("TOML syntax error: {}", message.trim()),
            allowed: String::new(),
            suggestion: None,
            snippet: span.as_ref().and_then(|s| self.snippet(s)),
        })
    }

    /// An error at `field`, located in the user's text. `value` is the resolved
    /// value; when the user wrote the field, the text as written replaces it.
    #[allow(clippy::too_many_arguments)] // one private constructor; a struct would only rename them
    fn at_field(
        &self,
        doc: &toml_edit::Document<&str>,
        kind: InputErrorKind,
        field: &str,
        value: Option<String>,
        problem: String,
        allowed: String,
        suggestion: Option<String>,
    ) -> Box<InputError> {
        let found = locate(doc.as_table(), field);
        let point = match kind {
            InputErrorKind::UnknownField | InputErrorKind::MissingField => found.key.clone(),
            _ => found.value.clone().or(found.key.clone()),
        };
        let value = match (&found.value, value) {
            (Some(span), Some(_)) if found.complete => {
                self.text.get(span.clone()).map(|s| s.trim().to_string())
            }
            (_, Some(v)) if v.is_empty() => None,
            (_, Some(v)) if !found.complete => Some(format!("{v} (default)")),
            (_, v) => v,
        };
        Box::new(InputError {
            origin: self.origin.to_string(),
            kind,
            // A field with nothing of its path in the file (a missing top-level
            // key, a default that conflicts): the file itself, from its start.
            location: Some(
                point
                    .as_ref()
                    .map_or(Location { line: 1, column: 1 }, |s| self.location(s.start)),
            ),
            field: field.to_string(),
            value,
            problem,
            allowed,
            suggestion,
            snippet: point.as_ref().and_then(|s| self.snippet(s)),
        })
    }

    /// Maps a serde failure at `path` (from the merged document) to the user's text.
    fn deserialize_error(
        &self,
        doc: &toml_edit::Document<&str>,
        path: &str,
        message: &str,
    ) -> Box<InputError> {
        let path = if path == "." { "" } else { path };
        if let Some(rest) = message.strip_prefix("unknown field `") {
            let (name, expected) = rest.split_once('`').unwrap_or((rest, ""));
            let names = backticked(expected);
            // serde_path_to_error's path may or may not end at the unknown key.
            let field = if path.rsplit('.').next() == Some(name) {
                path.to_string()
            } else if locate(doc.as_table(), &join(path, name)).complete {
                join(path, name)
            } else {
                // Inside a tagged table the path stops at the table: find the key.
                find_path(doc.as_table(), path, &|p, _| {
                    p.rsplit('.').next() == Some(name)
                })
                .unwrap_or_else(|| join(path, name))
            };
            if let Some((_, why)) = REMOVED_FIELDS.iter().find(|(f, _)| *f == field) {
                return self.at_field(
                    doc,
                    InputErrorKind::UnknownField,
                    &field,
                    None,
                    "removed field".into(),
                    (*why).to_string(),
                    None,
                );
            }
            return self.at_field(
                doc,
                InputErrorKind::UnknownField,
                &field,
                None,
                "unknown field".into(),
                one_of(&names, "no fields here"),
                nearest(name, &names),
            );
        }
        if let Some(rest) = message.strip_prefix("unknown variant `") {
            let (name, expected) = rest.split_once('`').unwrap_or((rest, ""));
            let names = backticked(expected);
            // Tagged tables report the table; point at its `kind`.
            let field = if locate(doc.as_table(), &join(path, "kind")).complete {
                join(path, "kind")
            } else {
                path.to_string()
            };
            return self.at_field(
                doc,
                InputErrorKind::WrongType,
                &field,
                Some(format!("{name:?}")),
                "unknown variant".into(),
                one_of(&names, "no variants"),
                nearest(name, &names),
            );
        }
        if let Some(rest) = message.strip_prefix("missing field `") {
            let name = rest.split('`').next().unwrap_or(rest);
            let field = join(path, name);
            return self.at_field(
                doc,
                InputErrorKind::MissingField,
                &field,
                None,
                "missing required field".into(),
                required_hint(&field).into(),
                None,
            );
        }
        // invalid type / value / length: "invalid type: string \"x\", expected f64"
        let (problem, allowed) = match message.split_once(", expected ") {
            Some((what, expected)) => (what.to_string(), expected.to_string()),
            None => (message.to_string(), String::new()),
        };
        // Inside tagged tables serde buffers the table and the path stops at it;
        // find the user's value the message describes.
        let found = locate(doc.as_table(), path);
        let field = match (&found.value, found.complete) {
            (None, true) => find_value(doc.as_table(), path, &problem).unwrap_or(path.to_string()),
            _ => path.to_string(),
        };
        self.at_field(
            doc,
            InputErrorKind::WrongType,
            &field,
            Some(String::new()),
            problem,
            friendly_type(&allowed),
            None,
        )
    }
}

/// The path (under `path`) of the first value in the user's document that serde's
/// `problem` describes (`invalid type: string "x"`, `invalid type: integer `3``,
/// `invalid length 1`, ...).
fn find_value(root: &Table, path: &str, problem: &str) -> Option<String> {
    let what = problem
        .strip_prefix("invalid type: ")
        .or_else(|| problem.strip_prefix("invalid value: "))
        .unwrap_or(problem);
    let ticked = || what.split('`').nth(1);
    let matches = |v: &Value| -> bool {
        match v {
            Value::String(s) => what
                .strip_prefix("string ")
                .is_some_and(|q| *q == format!("{:?}", s.value())),
            Value::Integer(i) => {
                what.starts_with("integer") && ticked() == Some(&i.value().to_string())
            }
            Value::Float(f) => {
                what.starts_with("floating point")
                    && ticked().and_then(|t| t.parse::<f64>().ok()) == Some(*f.value())
            }
            Value::Boolean(b) => {
                what.starts_with("boolean") && ticked() == Some(&b.value().to_string())
            }
            Value::Array(a) => what
                .strip_prefix("invalid length ")
                .and_then(|n| n.parse::<usize>().ok())
                .is_some_and(|n| n == a.len()),
            _ => false,
        }
    };
    find_path(root, path, &|_, node| match node {
        Node::Value(v) => matches(v),
        Node::Array(a) => matches(&Value::Array((*a).clone())),
        _ => false,
    })
}

/// The first path under `path` (pre-order, in the user's order) whose node
/// satisfies `pred(path, node)`.
fn find_path(root: &Table, path: &str, pred: &dyn Fn(&str, &Node<'_>) -> bool) -> Option<String> {
    fn walk(node: Node<'_>, path: &str, pred: &dyn Fn(&str, &Node<'_>) -> bool) -> Option<String> {
        if pred(path, &node) {
            return Some(path.to_string());
        }
        match node {
            Node::Table(t) => t
                .iter()
                .find_map(|(k, item)| walk(Node::of_item(item), &join(path, k), pred)),
            Node::Inline(t) => t
                .iter()
                .find_map(|(k, v)| walk(Node::of_value(v), &join(path, k), pred)),
            Node::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, v)| walk(Node::of_value(v), &format!("{path}[{i}]"), pred)),
            Node::Tables(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, t)| walk(Node::Table(t), &format!("{path}[{i}]"), pred)),
            Node::Value(_) | Node::None => None,
        }
    }
    let mut node = Node::Table(root);
    for seg in parse_path(path) {
        node = node.child(&seg)?.0;
    }
    walk(node, path, pred)
}

/// What a required field takes.
fn required_hint(field: &str) -> &'static str {
    match field {
        "name" => "a name, e.g. `name = \"my-run\"`",
        "duration_s" => "the simulated time in seconds, e.g. `duration_s = 5.0`",
        f if f.ends_with(".kind") || f == "kind" => "a `kind = \"...\"` line",
        _ => "a value",
    }
}

/// Serde's type names in user terms.
fn friendly_type(expected: &str) -> String {
    match expected {
        "f64" => "a number".into(),
        "u64" | "u32" => "a whole number >= 0".into(),
        "a string" | "a borrowed string" => "a string".into(),
        e if e.starts_with("internally tagged enum") => "a table with a `kind` key".into(),
        e if e.starts_with("struct ") => "a table".into(),
        e => e.to_string(),
    }
}

/// The names between backticks in serde's "expected one of `a`, `b`".
fn backticked(s: &str) -> Vec<String> {
    s.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn one_of(names: &[String], none: &str) -> String {
    match names {
        [] => none.to_string(),
        [one] => format!("`{one}`"),
        many => {
            let list: Vec<String> = many.iter().map(|n| format!("`{n}`")).collect();
            format!("one of {}", list.join(", "))
        }
    }
}

/// The valid name closest to `name` ([`crate::suggest::nearest`]).
pub(crate) fn nearest(name: &str, names: &[String]) -> Option<String> {
    crate::suggest::nearest(name, names)
}

/// Refuses `nan` and `inf` anywhere in the user's document.
fn refuse_non_finite(ctx: &Ctx<'_>, root: &Table) -> Result<(), Box<InputError>> {
    fn walk(ctx: &Ctx<'_>, node: Node<'_>, path: &str) -> Result<(), Box<InputError>> {
        let bad = |span: Option<Range<usize>>, value: f64| -> Box<InputError> {
            Box::new(InputError {
                origin: ctx.origin.to_string(),
                kind: InputErrorKind::NonFinite,
                location: span.as_ref().map(|s| ctx.location(s.start)),
                field: path.to_string(),
                value: Some(
                    span.as_ref()
                        .and_then(|s| ctx.text.get(s.clone()))
                        .map_or_else(|| value.to_string(), |s| s.trim().to_string()),
                ),
                problem: String::new(),
                allowed: "a finite number (nan and inf are refused)".into(),
                suggestion: None,
                snippet: span.as_ref().and_then(|s| ctx.snippet(s)),
            })
        };
        match node {
            Node::Table(t) => {
                for (k, item) in t.iter() {
                    walk(ctx, Node::of_item(item), &join(path, k))?;
                }
            }
            Node::Inline(t) => {
                for (k, v) in t.iter() {
                    walk(ctx, Node::of_value(v), &join(path, k))?;
                }
            }
            Node::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    walk(ctx, Node::of_value(v), &format!("{path}[{i}]"))?;
                }
            }
            Node::Tables(a) => {
                for (i, t) in a.iter().enumerate() {
                    walk(ctx, Node::Table(t), &format!("{path}[{i}]"))?;
                }
            }
            Node::Value(Value::Float(f)) if !f.value().is_finite() => {
                return Err(bad(f.span(), *f.value()));
            }
            Node::Value(_) | Node::None => {}
        }
        Ok(())
    }
    walk(ctx, Node::Table(root), "")
}

#[cfg(test)]
mod tests;
