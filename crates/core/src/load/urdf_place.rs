//! Where in a URDF text an error of urdf-rs is.
//!
//! urdf-rs reads a URDF through serde, whose words say what is wrong (``missing field
//! `filename` ``, `invalid float literal`) but not where: in a vendor URDF of thousands of lines
//! that does not find the element. [`locate`] reads the text again with roxmltree, which keeps
//! every node's position, and walks the elements urdf-rs 0.10.0 reads, in the order it reads
//! them, to the first one that breaks the rule its words name. When no element does (another
//! error, or one this walk does not model) there is no place, and the error stays urdf-rs's own.

use core::fmt;
use std::borrow::ToOwned;
use std::format;
use std::string::String;
use std::vec::Vec;

use roxmltree::{Document, Node, ParsingOptions};

/// Where urdf-rs's error is in a URDF text, and what is wrong there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfPlace {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1, in characters.
    pub column: u32,
    /// The element there (`mesh`); `None` when the text is not well-formed XML. (Names and
    /// values from the text are cut to a few dozen characters.)
    pub element: Option<String>,
    /// The element's own `name`, when it is a link, joint or material.
    pub name: Option<String>,
    /// The link or joint (or top-level material) the element is in.
    pub context: Option<UrdfOwner>,
    /// What is wrong with it.
    pub problem: UrdfProblem,
}

/// A link, joint or top-level material of a URDF, as the place an element is in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfOwner {
    /// `link`, `joint` or `material`.
    pub kind: &'static str,
    /// Its `name` attribute, if it has one.
    pub name: Option<String>,
}

/// What is wrong at a [`UrdfPlace`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum UrdfProblem {
    /// An attribute urdf-rs requires (it has no default) is missing.
    MissingAttribute(&'static str),
    /// A child element urdf-rs requires is missing.
    MissingChild(&'static str),
    /// The element is the second of its kind in its parent, which urdf-rs reads once.
    Repeated,
    /// The element is one of a list (a link's `<visual>` elements) that urdf-rs reads only as one
    /// run of adjacent elements, and another element (`between`) splits the run.
    SplitList {
        /// The element between this one and the earlier ones of its kind.
        between: String,
    },
    /// An attribute is not `count` numbers.
    NotNumbers {
        /// The attribute.
        attribute: &'static str,
        /// Its value (cut to a few dozen characters).
        value: String,
        /// How many numbers urdf-rs reads from it.
        count: usize,
    },
    /// A joint's `type` is none of the URDF joint types.
    UnknownJointType(String),
    /// A `<geometry>` holds no shape element.
    NoShape,
    /// The first element in a `<geometry>` is no shape.
    NotAShape,
    /// A `<geometry>` holds a second element after its shape.
    SecondShape,
    /// The text is not well-formed XML: roxmltree's words.
    Xml(String),
}

/// URDF joint types, as urdf-rs spells them.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The shapes of a `<geometry>`.
const SHAPES: [&str; 5] = ["box", "cylinder", "capsule", "sphere", "mesh"];

/// Longest attribute value or name quoted in a message, characters.
const QUOTE_CHARS: usize = 60;

impl fmt::Display for UrdfPlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}: ", self.line, self.column)?;
        if let Some(element) = &self.element {
            write!(f, "<{element}>")?;
            if let Some(name) = &self.name {
                write!(f, " \"{name}\"")?;
            }
            match &self.context {
                Some(UrdfOwner {
                    kind,
                    name: Some(name),
                }) => write!(f, " in {kind} \"{name}\"")?,
                Some(UrdfOwner { kind, name: None }) => write!(f, " in a {kind} without a name")?,
                None => {}
            }
            f.write_str(" ")?;
        }
        match &self.problem {
            UrdfProblem::MissingAttribute(a) => write!(f, "has no `{a}` attribute"),
            UrdfProblem::MissingChild(c) => write!(f, "has no <{c}> element"),
            UrdfProblem::Repeated => {
                f.write_str("is the second of its kind here; urdf-rs reads one")
            }
            UrdfProblem::SplitList { between } => write!(
                f,
                "is apart from the earlier ones of its kind, after <{between}>; urdf-rs reads them only when they are adjacent"
            ),
            UrdfProblem::NotNumbers {
                attribute,
                value,
                count: 1,
            } => write!(f, "has {attribute}={value:?}, not a number"),
            UrdfProblem::NotNumbers {
                attribute,
                value,
                count,
            } => write!(f, "has {attribute}={value:?}, not {count} numbers"),
            UrdfProblem::UnknownJointType(t) => {
                write!(f, "has type={t:?}, not one of {}", JOINT_TYPES.join(", "))
            }
            UrdfProblem::NoShape => write!(f, "holds no shape ({})", SHAPES.join(", ")),
            UrdfProblem::NotAShape => write!(f, "is not a shape ({})", SHAPES.join(", ")),
            UrdfProblem::SecondShape => {
                f.write_str("is a second element in its <geometry>; urdf-rs reads one shape")
            }
            UrdfProblem::Xml(m) => write!(f, "the XML is not well-formed: {m}"),
        }
    }
}

/// `s` cut to [`QUOTE_CHARS`] characters (an attribute can be megabytes long).
fn cut(s: &str) -> String {
    match s.char_indices().nth(QUOTE_CHARS) {
        Some((end, _)) => format!("{}…", s.get(..end).unwrap_or_default()),
        None => s.to_owned(),
    }
}

/// How urdf-rs 0.10.0 reads one URDF element (its `deserialize.rs`).
struct Kind {
    name: &'static str,
    /// Attributes without a serde default.
    required: &'static [&'static str],
    /// Child elements without a serde default.
    required_children: &'static [&'static str],
    /// Attributes read as numbers, with how many: 1 is one float, 3 and 4 a vector of floats.
    numbers: &'static [(&'static str, usize)],
    /// Child elements read once each (urdf-rs skips the others, so they are not searched).
    children: &'static [&'static str],
    /// Child elements read as a list.
    lists: &'static [&'static str],
}

const NOTHING: Kind = Kind {
    name: "",
    required: &[],
    required_children: &[],
    numbers: &[],
    children: &[],
    lists: &[],
};

const INERTIA: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

/// Every element urdf-rs reads below `<robot>`. `<geometry>` is read apart (its one child is a
/// shape, named by the child's tag).
const KINDS: &[Kind] = &[
    Kind {
        name: "link",
        required: &["name"],
        children: &["inertial"],
        lists: &["visual", "collision"],
        ..NOTHING
    },
    Kind {
        name: "inertial",
        required_children: &["mass", "inertia"],
        children: &["origin", "mass", "inertia"],
        ..NOTHING
    },
    Kind {
        name: "origin",
        numbers: &[("xyz", 3), ("rpy", 3)],
        ..NOTHING
    },
    Kind {
        name: "mass",
        required: &["value"],
        numbers: &[("value", 1)],
        ..NOTHING
    },
    Kind {
        name: "inertia",
        required: &INERTIA,
        numbers: &[
            ("ixx", 1),
            ("ixy", 1),
            ("ixz", 1),
            ("iyy", 1),
            ("iyz", 1),
            ("izz", 1),
        ],
        ..NOTHING
    },
    Kind {
        name: "visual",
        required_children: &["geometry"],
        children: &["origin", "geometry", "material"],
        ..NOTHING
    },
    Kind {
        name: "collision",
        required_children: &["geometry"],
        children: &["origin", "geometry"],
        ..NOTHING
    },
    Kind {
        name: "box",
        required: &["size"],
        numbers: &[("size", 3)],
        ..NOTHING
    },
    Kind {
        name: "cylinder",
        required: &["radius", "length"],
        numbers: &[("radius", 1), ("length", 1)],
        ..NOTHING
    },
    Kind {
        name: "capsule",
        required: &["radius", "length"],
        numbers: &[("radius", 1), ("length", 1)],
        ..NOTHING
    },
    Kind {
        name: "sphere",
        required: &["radius"],
        numbers: &[("radius", 1)],
        ..NOTHING
    },
    Kind {
        name: "mesh",
        required: &["filename"],
        numbers: &[("scale", 3)],
        ..NOTHING
    },
    Kind {
        name: "material",
        required: &["name"],
        children: &["color", "texture"],
        ..NOTHING
    },
    Kind {
        name: "color",
        required: &["rgba"],
        numbers: &[("rgba", 4)],
        ..NOTHING
    },
    Kind {
        name: "texture",
        required: &["filename"],
        ..NOTHING
    },
    Kind {
        name: "joint",
        required: &["name", "type"],
        required_children: &["parent", "child"],
        children: &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "calibration",
            "dynamics",
            "mimic",
            "safety_controller",
        ],
        ..NOTHING
    },
    Kind {
        name: "parent",
        required: &["link"],
        ..NOTHING
    },
    Kind {
        name: "child",
        required: &["link"],
        ..NOTHING
    },
    Kind {
        name: "axis",
        required: &["xyz"],
        numbers: &[("xyz", 3)],
        ..NOTHING
    },
    // Read so before URDF 1.2; from 1.2 on urdf-rs checks and fills a limit itself first (see
    // `Walk::v1_2`). `acceleration`, `deceleration` and `jerk` it drops before 1.2.
    Kind {
        name: "limit",
        required: &["velocity"],
        numbers: &[("lower", 1), ("upper", 1), ("effort", 1), ("velocity", 1)],
        ..NOTHING
    },
    Kind {
        name: "calibration",
        numbers: &[("rising", 1), ("falling", 1)],
        ..NOTHING
    },
    Kind {
        name: "dynamics",
        numbers: &[("damping", 1), ("friction", 1)],
        ..NOTHING
    },
    Kind {
        name: "mimic",
        required: &["joint"],
        numbers: &[("multiplier", 1), ("offset", 1)],
        ..NOTHING
    },
    Kind {
        name: "safety_controller",
        required: &["k_velocity"],
        numbers: &[
            ("soft_lower_limit", 1),
            ("soft_upper_limit", 1),
            ("k_position", 1),
            ("k_velocity", 1),
        ],
        ..NOTHING
    },
];

/// The rule an error message of urdf-rs names.
#[derive(Debug, PartialEq)]
enum Rule<'m> {
    /// ``missing field `X` ``: an element that needs `X` lacks it.
    Missing(&'m str),
    /// `invalid float literal`: an attribute that is one number does not read as one.
    Float,
    /// `Wrong vector element count, expected N found M for [V]`: an attribute that is `count`
    /// numbers does not hold that many (urdf-rs skips the words that are no number); `value`
    /// is V, the value urdf-rs quotes, when the search asks for it.
    Numbers {
        count: usize,
        value: Option<&'m str>,
    },
    /// ``unknown variant `V` ``: a joint type or a shape that is not one.
    Variant(&'m str),
    /// ``duplicate field `X` ``: an element read once given twice, or a list split.
    Duplicate(&'m str),
    /// An empty `<geometry>` (serde-xml-rs finds its end where a shape should be).
    EmptyGeometry,
    /// A `<geometry>` with a second element `X` after its shape.
    SecondShape(&'m str),
}

impl<'m> Rule<'m> {
    /// The rule urdf-rs's `message` names, if it is one this search knows.
    fn of(message: &'m str) -> Option<Rule<'m>> {
        if let Some(m) = message.strip_prefix("custom: ") {
            if let Some(field) = between(m, "missing field `", "`") {
                return Some(Rule::Missing(field));
            }
            if m == "invalid float literal" || m == "cannot parse float from empty string" {
                return Some(Rule::Float);
            }
            if let Some(rest) = m.strip_prefix("Wrong vector element count, expected ") {
                let count = rest.split(' ').next()?.parse().ok()?;
                let value = rest
                    .split_once(" for [")
                    .and_then(|(_, v)| v.strip_suffix(']'));
                return Some(Rule::Numbers { count, value });
            }
            if let Some(rest) = m.strip_prefix("unknown variant `") {
                return rest
                    .split_once("`, expected")
                    .map(|(v, _)| Rule::Variant(v));
            }
            if let Some(field) = between(m, "duplicate field `", "`") {
                return Some(Rule::Duplicate(field));
            }
            return None;
        }
        if message.starts_with("Expected token") {
            if message.ends_with("found EndElement(geometry)") {
                return Some(Rule::EmptyGeometry);
            }
            if let Some((_, rest)) = message.split_once("found StartElement(") {
                return rest.split_once(',').map(|(tag, _)| Rule::SecondShape(tag));
            }
        }
        None
    }
}

/// The text of `s` between `start` and `end`, when `s` is exactly `start`, it and `end`.
fn between<'s>(s: &'s str, start: &str, end: &str) -> Option<&'s str> {
    s.strip_prefix(start)?.strip_suffix(end)
}

/// Where urdf-rs's error `message` on the URDF `text` is, when a search finds it.
pub(super) fn locate(text: &str, message: &str) -> Option<UrdfPlace> {
    let options = ParsingOptions {
        // A DTD is no reason to give up the search (roxmltree refuses one by default); it guards
        // against entity expansion bombs itself.
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = match Document::parse_with_options(text, options) {
        Ok(doc) => doc,
        Err(e) => return xml_place(&e, message),
    };
    let rule = Rule::of(message)?;
    let root = doc.root_element();
    let walk = Walk {
        rule,
        v1_2: is_v1_2(root),
    };
    let hit = walk.robot(root).or_else(|| match walk.rule {
        // The value urdf-rs quotes may be spaced otherwise than the text's (XML normalises the
        // white space of attributes): then any attribute of the wrong count.
        Rule::Numbers {
            count,
            value: Some(_),
        } => Walk {
            rule: Rule::Numbers { count, value: None },
            v1_2: walk.v1_2,
        }
        .robot(root),
        _ => None,
    })?;
    let (line, column) = line_col(text, hit.at);
    Some(UrdfPlace {
        line,
        column,
        element: Some(cut(hit.element)),
        name: hit.name.map(cut),
        context: hit.owner.map(|o| UrdfOwner {
            kind: o.kind,
            name: o.name.map(cut),
        }),
        problem: hit.problem,
    })
}

/// The place of roxmltree's syntax error `e`, when urdf-rs's `message` is one of the two syntax
/// errors of its XML reader (RustyXML) that have no position (its others say "Line: L, Column:
/// C" already) and `e` has one.
fn xml_place(e: &roxmltree::Error, message: &str) -> Option<UrdfPlace> {
    if !matches!(
        message,
        "Elements not properly nested" | "No elements found"
    ) {
        return None;
    }
    match e {
        // These have no position (roxmltree gives them line 1, column 1).
        roxmltree::Error::NoRootNode
        | roxmltree::Error::UnclosedRootNode
        | roxmltree::Error::UnexpectedEndOfStream
        | roxmltree::Error::DtdDetected
        | roxmltree::Error::NodesLimitReached
        | roxmltree::Error::AttributesLimitReached
        | roxmltree::Error::NamespacesLimitReached => None,
        _ => {
            let pos = e.pos();
            // roxmltree's words carry their position as " at L:C", said once here already.
            let words = format!("{e}").replacen(&format!(" at {pos}"), "", 1);
            Some(UrdfPlace {
                line: pos.row,
                column: pos.col,
                element: None,
                name: None,
                context: None,
                problem: UrdfProblem::Xml(words),
            })
        }
    }
}

/// The robot is URDF 1.2 or later, read as urdf-rs reads its `version` ("1.2"; anything else,
/// or none, is 1.0).
fn is_v1_2(robot: Node<'_, '_>) -> bool {
    let version = robot.attribute("version").and_then(|v| {
        let (major, minor) = v.trim().split_once('.')?;
        Some((major.parse::<u32>().ok()?, minor.parse::<u32>().ok()?))
    });
    version.is_some_and(|v| v >= (1, 2))
}

/// The link, joint or material an element is in, as found.
#[derive(Clone, Copy)]
struct Owner<'a> {
    kind: &'static str,
    name: Option<&'a str>,
}

/// The element found: where (a byte offset of the text), its tag, its own name (of a link, joint
/// or material), the link or joint it is in, what is wrong.
struct Hit<'a> {
    at: usize,
    element: &'a str,
    name: Option<&'a str>,
    owner: Option<Owner<'a>>,
    problem: UrdfProblem,
}

/// A search for the first element that breaks `rule`.
struct Walk<'m> {
    rule: Rule<'m>,
    /// URDF 1.2 or later: urdf-rs checks and completes each joint's `<limit>` before reading it,
    /// so the limit neither misses a field nor holds a bad number then.
    v1_2: bool,
}

impl Walk<'_> {
    /// The robot's elements in urdf-rs's order: it reads every link, then every joint, then
    /// every top-level material (each in text order), and skips other top-level elements.
    fn robot<'a>(&self, robot: Node<'a, '_>) -> Option<Hit<'a>> {
        for kind in ["link", "joint", "material"] {
            for node in robot.children().filter(|n| tag(*n) == Some(kind)) {
                if let Some(hit) = self.element(node, kind, None) {
                    return Some(hit);
                }
            }
        }
        None
    }

    /// The first break of the rule in `node`, read as `kind`, or in its children, in the order
    /// serde reads them: its attributes, then its children, then its missing fields (known only
    /// at its end). `owner` is the link or joint (or top-level material) `node` is in.
    fn element<'a>(
        &self,
        node: Node<'a, '_>,
        kind: &str,
        owner: Option<Owner<'a>>,
    ) -> Option<Hit<'a>> {
        let k = KINDS.iter().find(|k| k.name == kind)?;
        let element = node.tag_name().name();
        // Links, joints and materials are named. A link, a joint and a top-level material are
        // what the elements in them are in; a visual's material is in its link.
        let is_owner = kind == "link" || kind == "joint" || (kind == "material" && owner.is_none());
        let name = (is_owner || kind == "material")
            .then(|| node.attribute("name"))
            .flatten();
        let inner = if is_owner {
            Some(Owner { kind: k.name, name })
        } else {
            owner
        };
        let hit = |at: usize, problem: UrdfProblem| Hit {
            at,
            element,
            name,
            owner,
            problem,
        };
        let limit_read_as_is = !(kind == "limit" && self.v1_2);
        for a in node.attributes() {
            let value = a.value();
            if kind == "joint"
                && a.name() == "type"
                && let Rule::Variant(v) = self.rule
                && value == v
                && !JOINT_TYPES.contains(&value)
            {
                return Some(hit(
                    a.range().start,
                    UrdfProblem::UnknownJointType(cut(value)),
                ));
            }
            let Some(&(attribute, count)) = k.numbers.iter().find(|(n, _)| *n == a.name()) else {
                continue;
            };
            if !limit_read_as_is {
                continue;
            }
            let bad = match self.rule {
                Rule::Float => count == 1 && value.trim().parse::<f64>().is_err(),
                Rule::Numbers {
                    count: want,
                    value: quoted,
                } => {
                    count == want
                        && numbers(value) != count
                        && quoted.is_none_or(|q| q.split_whitespace().eq(value.split_whitespace()))
                }
                _ => false,
            };
            if bad {
                return Some(hit(
                    a.range().start,
                    UrdfProblem::NotNumbers {
                        attribute,
                        value: cut(value),
                        count,
                    },
                ));
            }
        }
        let mut seen: Vec<&str> = Vec::new();
        let mut last: Option<&str> = None;
        for child in read_order(node, kind) {
            let Some(child_tag) = tag(child) else {
                continue;
            };
            let Some(field) = k
                .children
                .iter()
                .chain(k.lists)
                .find(|f| **f == child_tag)
                .copied()
            else {
                continue;
            };
            if seen.contains(&field) {
                let problem = if !k.lists.contains(&field) {
                    Some(UrdfProblem::Repeated)
                } else {
                    last.filter(|l| *l != field)
                        .map(|l| UrdfProblem::SplitList {
                            between: l.to_owned(),
                        })
                };
                if let Some(problem) = problem {
                    if self.rule == Rule::Duplicate(field) {
                        return Some(Hit {
                            at: child.range().start,
                            element: field,
                            name: None,
                            owner: inner,
                            problem,
                        });
                    }
                    // serde stops at the repeat: nothing after it is read.
                    return None;
                }
            } else {
                seen.push(field);
            }
            last = Some(field);
            let found = if field == "geometry" {
                self.geometry(child, inner)
            } else {
                self.element(child, field, inner)
            };
            if found.is_some() {
                return found;
            }
        }
        if let Rule::Missing(field) = self.rule {
            let has =
                |f: &str| node.attribute(f).is_some() || node.children().any(|c| tag(c) == Some(f));
            if let Some(a) = k.required.iter().find(|a| **a == field)
                && limit_read_as_is
                && !has(a)
            {
                return Some(hit(node.range().start, UrdfProblem::MissingAttribute(a)));
            }
            if let Some(c) = k.required_children.iter().find(|c| **c == field)
                && !has(c)
            {
                return Some(hit(node.range().start, UrdfProblem::MissingChild(c)));
            }
        }
        None
    }

    /// A `<geometry>`: its first element (or text) is its shape, and nothing may follow it.
    fn geometry<'a>(&self, node: Node<'a, '_>, owner: Option<Owner<'a>>) -> Option<Hit<'a>> {
        let hit = |n: Node<'a, '_>, problem: UrdfProblem| Hit {
            at: n.range().start,
            element: n.tag_name().name(),
            name: None,
            owner,
            problem,
        };
        let text_of = |n: Node<'a, '_>| n.text().map(str::trim).filter(|t| !t.is_empty());
        let Some(first) = node
            .children()
            .find(|c| c.is_element() || (c.is_text() && text_of(*c).is_some()))
        else {
            return (self.rule == Rule::EmptyGeometry).then(|| hit(node, UrdfProblem::NoShape));
        };
        let Some(shape) = tag(first) else {
            // Text where the shape should be: serde takes it for the shape's name.
            return match self.rule {
                Rule::Variant(v) if text_of(first) == Some(v) => {
                    Some(hit(node, UrdfProblem::NoShape))
                }
                _ => None,
            };
        };
        if !SHAPES.contains(&shape) {
            return match self.rule {
                Rule::Variant(v) if v == shape => Some(hit(first, UrdfProblem::NotAShape)),
                _ => None,
            };
        }
        if let Some(found) = self.element(first, shape, owner) {
            return Some(found);
        }
        let second = node.children().filter(|c| c.is_element()).nth(1)?;
        match self.rule {
            Rule::SecondShape(t) if tag(second) == Some(t) => {
                Some(hit(second, UrdfProblem::SecondShape))
            }
            _ => None,
        }
    }
}

/// The tag of an element node (its local name, as serde-xml-rs matches it), `None` for others.
fn tag<'a>(node: Node<'a, '_>) -> Option<&'a str> {
    node.is_element().then(|| node.tag_name().name())
}

/// `node`'s child elements in the order urdf-rs reads them: it moves a link's `<collision>`
/// elements after its `<visual>` and `<inertial>` elements (which keep their text order).
fn read_order<'a, 'i>(node: Node<'a, 'i>, kind: &str) -> Vec<Node<'a, 'i>> {
    let mut children: Vec<Node<'a, 'i>> = node.children().filter(|c| c.is_element()).collect();
    if kind == "link" {
        // A stable sort: the collisions last, everything else in place.
        children.sort_by_key(|c| tag(*c) == Some("collision"));
    }
    children
}

/// How many numbers urdf-rs reads from a vector attribute: the words that are numbers.
fn numbers(value: &str) -> usize {
    value
        .split_whitespace()
        .filter(|w| w.parse::<f64>().is_ok())
        .count()
}

/// The line and column (from 1; the column in characters) of the byte offset `at` of `text`
/// (clamped to the text, and back to a character boundary).
fn line_col(text: &str, at: usize) -> (u32, u32) {
    let mut end = at.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = text.get(..end).unwrap_or_default();
    let line = before.bytes().filter(|b| *b == b'\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    let to_u32 = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    (to_u32(line), to_u32(column))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_of_urdf_rs_messages() {
        assert_eq!(
            Rule::of("custom: missing field `filename`"),
            Some(Rule::Missing("filename"))
        );
        assert_eq!(Rule::of("custom: invalid float literal"), Some(Rule::Float));
        assert_eq!(
            Rule::of("custom: Wrong vector element count, expected 3 found 2 for [0 x 0]"),
            Some(Rule::Numbers {
                count: 3,
                value: Some("0 x 0")
            })
        );
        assert_eq!(
            Rule::of("custom: unknown variant `hinge`, expected one of `revolute`, `fixed`"),
            Some(Rule::Variant("hinge"))
        );
        assert_eq!(
            Rule::of("custom: duplicate field `origin`"),
            Some(Rule::Duplicate("origin"))
        );
        assert_eq!(
            Rule::of(
                "Expected token &XmlEvent::Characters(ref name) |\n&XmlEvent::StartElement { name: OwnedName { local_name: ref name, .. }, .. }, found EndElement(geometry)"
            ),
            Some(Rule::EmptyGeometry)
        );
        assert_eq!(
            Rule::of(
                "Expected token XmlEvent::EndElement { name, .. }, found StartElement(box, {}, [size -> 1 1 1])"
            ),
            Some(Rule::SecondShape("box"))
        );
        assert_eq!(Rule::of("custom: something else"), None);
        assert_eq!(Rule::of("No elements found"), None);
    }

    #[test]
    fn line_col_counts_characters_and_never_panics() {
        let text = "a\nßx\n";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, 2), (2, 1));
        // 'x' is at byte 4, the second character of line 2.
        assert_eq!(line_col(text, 4), (2, 2));
        // Inside 'ß' (bytes 2..4): back to its start.
        assert_eq!(line_col(text, 3), (2, 1));
        assert_eq!(line_col(text, 1000), (3, 1));
        assert_eq!(line_col("", 5), (1, 1));
    }

    #[test]
    fn long_values_are_cut() {
        let long = "x".repeat(1000);
        let c = cut(&long);
        assert_eq!(c.chars().count(), QUOTE_CHARS + 1);
        assert!(c.ends_with('…'));
        assert_eq!(cut("short"), "short");
    }

    #[test]
    fn weird_documents_give_no_place_and_no_panic() {
        for (text, message) in [
            ("", "No elements found"),
            ("<robot/>", "custom: missing field `name`"),
            ("<a><b><c/></b></a>", "custom: missing field `filename`"),
            ("<robot><link/></robot>", "custom: missing field `nothing`"),
            (
                "<robot><link name='a'><visual><geometry/></visual></link></robot>",
                "custom: invalid float literal",
            ),
            ("<robot", "Elements not properly nested"),
            (
                "<robot><link name='a'></robot>",
                "custom: missing field `name`",
            ),
        ] {
            let _ = locate(text, message);
        }
        assert_eq!(locate("<robot/>", "custom: missing field `name`"), None);
        // Syntax errors that have a position already, or that are not urdf-rs's XML reader's.
        let bad = "<robot>\n<link name=a/></robot>";
        assert_eq!(
            locate(
                bad,
                "Parse error; Line: 2, Column: 12, Reason: Attribute value not enclosed in ' or \""
            ),
            None
        );
        assert_eq!(locate(bad, "custom: missing field `name`"), None);
        assert!(matches!(
            locate(
                "<robot><link name='a'></robot>",
                "Elements not properly nested"
            ),
            Some(UrdfPlace {
                line: 1,
                problem: UrdfProblem::Xml(_),
                ..
            })
        ));
    }
}
