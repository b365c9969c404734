//! The texts a round writes for people: demonstration stubs per failure,
//! lessons and corrections as demonstrations with their provenance.

use super::*;

/// One stub per distinct failure (by kind and the concerned modules'
/// windows), as `(file name, text)`: the world a few moves before the
/// failure as the start, letters on the modules concerned, the failure and
/// the table's moves from there in comments, no moves: a person completes
/// it with the right ones.
pub fn stubs(failures: &[Failure], table_name: &str) -> Result<Vec<(String, String)>> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for f in failures {
        if !seen.insert(f.signature.clone()) {
            continue;
        }
        let k = out.len() + 1;
        let names: BTreeMap<char, Pos> = f
            .concerned
            .iter()
            .enumerate()
            .map(|(i, &p)| ((b'A' + i as u8) as char, p))
            .collect();
        let letter = |p: Pos| {
            names
                .iter()
                .find(|(_, &q)| q == p)
                .map(|(c, _)| c.to_string())
                .unwrap_or_else(|| p.to_string())
        };
        let mut text = format!(
            "// Stub written by `lrc teach` for the table {table_name}: complete it\n\
             // with the moves a demonstrator would make here (lettered modules\n\
             // only), then add it to the demonstrations.\n\
             // The failure: {}.\n",
            f.describe()
        );
        if !f.lead_in.is_empty() {
            // Follow the lettered modules through the lead-in moves.
            let mut at: BTreeMap<Pos, String> =
                names.iter().map(|(c, &p)| (p, c.to_string())).collect();
            let mut shown = Vec::new();
            for &(from, dir) in &f.lead_in {
                let who = at.remove(&from).unwrap_or_else(|| letter(from));
                shown.push(format!("{who} {dir}"));
                at.insert(from.step(dir), who);
            }
            text.push_str(&format!(
                "// The table's moves from this start: {}.\n",
                shown.join(", ")
            ));
        }
        let name = format!("stub-{k:03}");
        text.push_str(&format!(
            "demo {name}\n  start\n{}  // your moves here\nend\n",
            crate::demo::draw(&f.before, &names)
                .lines()
                .map(|l| format!("    {l}\n"))
                .collect::<String>()
        ));
        crate::demo::check_source(&Source::new(format!("{name}.demo"), text.clone()), 0)?;
        out.push((format!("{name}.demo"), text));
    }
    Ok(out)
}

/// The lessons of a round as one demonstration file's text: one
/// demonstration per lesson (the configuration, the teacher's answer for
/// the lettered module), the teacher and the episode in comments.
pub fn lessons_text(
    lessons: &[Lesson],
    teacher: &str,
    round: usize,
    command: Option<&str>,
) -> Result<String> {
    let mut out = format!(
        "// Taught by `lrc teach` in round {round}: the answers of the teacher {teacher}\n\
         // on configurations the compiled table's own episodes visit, where the\n\
         // table decided otherwise. Checked like any demonstration.\n\n{}\n",
        crate::demo::Author::header(teacher, Some(round as u32), command)
    );
    for (i, l) in lessons.iter().enumerate() {
        let teacher_says = match l.teacher {
            Step::Move { dir, .. } | Step::Decide { dir, .. } => dir.name(),
            Step::Stay { .. } => "STAY",
        };
        let rec = Recording {
            name: format!("taught-{round}-{}", i + 1),
            comments: vec![format!(
                "{} after {} moves: the table decides {}, the teacher {teacher_says}.",
                l.episode,
                l.moves,
                l.table.name()
            )],
            start: l.world.clone(),
            steps: vec![l.teacher],
            decisions_only: false,
            corrections: false,
            taught_by: None,
        };
        out.push_str(&rec.to_demo_text()?);
        out.push('\n');
    }
    Ok(out)
}

/// Where the teacher's decision contradicts a human label: the window, the
/// human label, the teacher's.
pub fn contradictions(
    human: &TrainingSet,
    teacher: &dyn Controller,
) -> Vec<(WindowKey, Label, Label)> {
    let mut out = BTreeMap::new();
    for s in &human.samples {
        let theirs = effective(s.key, teacher.decide(s.key));
        if theirs != effective(s.key, s.label) {
            out.entry(s.key).or_insert((s.label, theirs));
        }
    }
    out.into_iter().map(|(k, (h, t))| (k, h, t)).collect()
}

/// The world in which a sample of `set` was labelled (its module at
/// `origin.at` sees `key` there): the world before the move, after it, or
/// after the moves that precede a decision.
pub(super) fn sample_world(set: &DemoSet, origin: &crate::dataset::Origin, key: WindowKey) -> Option<World> {
    let demo = set.demos.get(origin.demo)?;
    let i = origin.move_index;
    let after = |n: usize| match n {
        0 => Some(demo.start.clone()),
        n => demo.moves.get(n - 1).map(|m| m.after.clone()),
    };
    [
        demo.moves.get(i).map(|m| m.before.clone()),
        demo.moves.get(i).map(|m| m.after.clone()),
        after(i),
    ]
    .into_iter()
    .flatten()
    .find(|w| w.modules().contains(&origin.at) && w.window(origin.at) == key)
}

/// The teacher's answers in the windows of `contradictions` (window,
/// people's label, the teacher's), as a `corrections` file for a person to
/// review: one demonstration per window (the world where people labelled
/// it, the module lettered, the teacher's decision), people's label and
/// where it is written in comments. A window where the teacher's move
/// would disconnect the robot is not proposed. A person keeps the corrections they accept and
/// deletes the rest; each kept one supersedes every other label of its
/// window. The text and how many it proposes; `None` when there is nothing
/// to propose.
pub fn corrections_text(
    set: &DemoSet,
    human: &TrainingSet,
    contradictions: &[(WindowKey, Label, Label)],
    teacher: &str,
    command: Option<&str>,
) -> Result<Option<(String, usize)>> {
    let mut out = format!(
        "// Corrections proposed by `lrc teach --corrections`: the teacher {teacher}\n\
         // decides otherwise than people in these windows. Review each: keep a\n\
         // demonstration to accept the teacher's answer (it then supersedes every\n\
         // other label of its window), delete it to keep people's label.\n\n{}\n",
        crate::demo::Author::header(teacher, None, command)
    );
    let mut n = 0;
    for &(key, _, theirs) in contradictions {
        let Some((sample, world)) = human.samples.iter().filter(|s| s.key == key).find_map(|s| {
            sample_world(set, &s.origin, key).map(|w| (s, w))
        }) else {
            continue;
        };
        let at = sample.origin.at;
        if theirs != Label::Stay && check_move(&world, at, theirs).is_err() {
            continue;
        }
        n += 1;
        let people = sample.label;
        let demo = &set.demos[sample.origin.demo];
        let step = if theirs == Label::Stay {
            Step::Stay { at }
        } else {
            Step::Decide { at, dir: theirs }
        };
        let rec = Recording {
            name: format!("correction-{n}"),
            comments: vec![format!(
                "{} ({}) labels this window {people} (move {}); the teacher decides {theirs}.",
                demo.name,
                set.file_of(demo).path,
                sample.origin.move_index + 1
            )],
            start: world,
            steps: vec![step],
            decisions_only: true,
            corrections: true,
            taught_by: None,
        };
        out.push_str(&rec.to_demo_text()?);
        out.push('\n');
    }
    Ok((n > 0).then_some((out, n)))
}
