//! The canonical `.lr` text of a table.
//!
//! A key design decision is that the printer owns the layout completely
//! (header order, one blank line between rules, symbols separated by one
//! space, two-space indent), so `lrc fmt` is `print(parse(file))` and two
//! tables are equal exactly when their printed texts are.

use std::fmt::Write;

use super::{Table, FORMAT_VERSION};

/// The canonical text of `table`. `parse(print(t)) == t` for every table.
pub fn print(table: &Table) -> String {
    let mut out = String::new();
    for line in table.comment() {
        push_comment(&mut out, "", line);
    }
    if !table.comment().is_empty() {
        out.push('\n');
    }
    let h = table.header();
    let _ = writeln!(out, "lrc-rules {FORMAT_VERSION}");
    let _ = writeln!(out, "name {}", quote(&h.name));
    let _ = writeln!(out, "window {}", h.window.text());
    let _ = writeln!(out, "combine {}", h.combine.text());
    for (k, v) in &h.meta {
        let _ = writeln!(out, "meta {k} {}", quote(v));
    }
    for rule in table.rules() {
        out.push('\n');
        for line in &rule.comment {
            push_comment(&mut out, "", line);
        }
        let _ = writeln!(out, "rule {} -> {}", rule.name, rule.action);
        for row in rule.pattern.picture() {
            let _ = writeln!(out, "  {row}");
        }
    }
    out
}

fn push_comment(out: &mut String, indent: &str, line: &str) {
    if line.is_empty() {
        let _ = writeln!(out, "{indent}//");
    } else {
        let _ = writeln!(out, "{indent}// {line}");
    }
}

/// A string in double quotes; `"`, `\` and tabs escaped.
pub(crate) fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
