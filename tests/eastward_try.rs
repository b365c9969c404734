//! THROWAWAY episode loop to try rules before lrc::sim lands. Delete then.
use lrc::lattice::{check_move, Illegal, Label, Pos, World};
use lrc::runtime::Controller;
use rand_core::{RngCore, SeedableRng};

#[derive(Debug)]
enum Out {
    Success(usize),
    Stuck(usize),
    Disc(usize, Pos, Label, usize),
    Timeout,
}

fn episode(
    t: &lrc::rules::TableController,
    mut w: World,
    random: Option<u64>,
    budget: usize,
) -> (Out, World) {
    let budget = std::env::var("BUDGET").ok().and_then(|s| s.parse().ok()).unwrap_or(budget);
    let x0 = w.centre_of_mass_x();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(random.unwrap_or(0));
    let mut moves = 0;
    loop {
        let mut order: Vec<Pos> = w.modules().iter().copied().collect();
        if random.is_some() {
            for i in (1..order.len()).rev() {
                let j = (rng.next_u64() % (i as u64 + 1)) as usize;
                order.swap(i, j);
            }
        }
        let mut moved = false;
        let mut current = order.clone();
        for i in 0..current.len() {
            let p = current[i];
            let key = w.window(p);
            let l = t.decide(key);
            if l == Label::Stay {
                continue;
            }
            match check_move(&w, p, l) {
                Ok(()) => {
                    if std::env::var("TRACE").is_ok() {
                        println!("{p:?} {l} rule {:?}", t.deciding_rule(key));
                    }
                    w.make_move(p, l).unwrap();
                    if std::env::var("TRACEW").is_ok() {
                        print!(
                            "{}",
                            lrc::lattice::render_around(&w, p, 3, &[(p.step(l), 'A')])
                        );
                    }
                    current[i] = p.step(l);
                    moved = true;
                    moves += 1;
                    if w.centre_of_mass_x() - x0 >= 5.0 {
                        return (Out::Success(moves), w);
                    }
                    if moves >= budget {
                        return (Out::Timeout, w);
                    }
                }
                Err(Illegal::Disconnects) => {
                    return (Out::Disc(moves, p, l, t.deciding_rule(key).unwrap()), w)
                }
                Err(_) => {}
            }
        }
        if !moved {
            return (Out::Stuck(moves), w);
        }
    }
}

#[test]
fn try_eastward() {
    let src = lrc::io::read_source(std::path::Path::new("rules/eastward.lr")).unwrap();
    let table = lrc::rules::parse(&src).unwrap();
    let c = table.controller();
    let max: u32 = std::env::var("MAXR")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(6);
    let seeds: u64 = std::env::var("SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let mut fails = 0;
    let mut rfails = 0;
    let mut rtotal = 0;
    for rows in 2..=max {
        for cols in 2..=max {
            let (o, w) = episode(&c, World::rectangle(rows, cols), None, 100_000);
            if !matches!(o, Out::Success(_)) {
                fails += 1;
                println!("seq {rows}x{cols}: {o:?}");
                if let Some((lo, hi)) = w.bounds() {
                    print!(
                        "{}",
                        lrc::lattice::render_around(
                            &w,
                            Pos::new((lo.x + hi.x) / 2, (lo.y + hi.y) / 2),
                            ((hi.x - lo.x).max(hi.y - lo.y) / 2 + 2),
                            &[]
                        )
                    );
                }
            }
            for s in std::env::var("SEED0")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(0)..seeds
            {
                rtotal += 1;
                let (o, w) = episode(&c, World::rectangle(rows, cols), Some(s), 100_000);
                if !matches!(o, Out::Success(_)) {
                    rfails += 1;
                    let kind = match &o {
                        Out::Stuck(_) => "stuck".to_string(),
                        Out::Disc(_, _, _, r) => format!("disc rule {r}"),
                        Out::Timeout => "timeout".into(),
                        _ => "?".into(),
                    };
                    println!("KIND {kind}");
                    if std::env::var("SHOW").is_ok() && rfails <= 40 {
                        println!("random {rows}x{cols} seed {s}: {o:?}");
                        if let Out::Disc(_, p, _, _) = o {
                            print!("{}", lrc::lattice::render_around(&w, p, 3, &[(p, 'A')]));
                        } else if let Some((lo, hi)) = w.bounds() {
                            print!(
                                "{}",
                                lrc::lattice::render_around(
                                    &w,
                                    Pos::new((lo.x + hi.x) / 2, (lo.y + hi.y) / 2),
                                    ((hi.x - lo.x).max(hi.y - lo.y) / 2 + 2),
                                    &[]
                                )
                            );
                        }
                    }
                }
            }
        }
    }
    println!("sequential fails {fails}; random fails {rfails}/{rtotal}");
}

fn score(t: &lrc::rules::Table, maxr: u32, seeds: u64, best: usize) -> usize {
    let c = t.controller();
    let mut s = 0;
    for rows in 2..=maxr {
        for cols in 2..=maxr {
            let (o, _) = episode(&c, World::rectangle(rows, cols), None, 20_000);
            if !matches!(o, Out::Success(_)) {
                s += 1000;
                if s > best {
                    return s;
                }
            }
        }
    }
    for rows in 2..=maxr {
        for cols in 2..=maxr {
            for seed in 0..seeds {
                let (o, _) = episode(&c, World::rectangle(rows, cols), Some(seed), 20_000);
                if !matches!(o, Out::Success(_)) {
                    s += 1;
                    if s > best {
                        return s;
                    }
                }
            }
        }
    }
    s
}

#[test]
fn search() {
    if std::env::var("SEARCH").is_err() {
        return;
    }
    use lrc::rules::{CellPattern, Pattern, Table};
    let src = lrc::io::read_source(std::path::Path::new(&std::env::var("START").unwrap_or("rules/eastward.lr".into()))).unwrap();
    let mut table = lrc::rules::parse(&src).unwrap();
    let mut best = score(&table, 5, 6, usize::MAX);
    println!("start {best}");
    for _iter in 0..3 {
        let mut improved = None;
        let rules = table.rules().to_vec();
        for (i, r) in rules.iter().enumerate() {
            // Removing the rule.
            let mut cands: Vec<Vec<lrc::rules::Rule>> = Vec::new();
            let mut without = rules.clone();
            without.remove(i);
            cands.push(without);
            for dx in -2..=2 {
                for dy in -2..=2 {
                    if r.pattern.at(dx, dy).is_none() {
                        continue;
                    }
                    for sym in [
                        CellPattern::Any,
                        CellPattern::NotModule,
                        CellPattern::Module,
                        CellPattern::Empty,
                        CellPattern::NotObstacle,
                    ] {
                        if r.pattern.at(dx, dy) == Some(sym) { continue; }
                        let p = Pattern::from_fn(|x, y| {
                            if (x, y) == (dx, dy) {
                                sym
                            } else {
                                r.pattern.at(x, y).unwrap()
                            }
                        });
                        let mut rs = rules.clone();
                        rs[i].pattern = p;
                        cands.push(rs);
                    }
                }
            }
            for rs in cands {
                let t = Table::new(table.header().clone(), rs).unwrap();
                let s = score(&t, 5, 6, best.saturating_sub(1));
                if s < best {
                    best = s;
                    std::fs::write("/tmp/search_best.lr", lrc::rules::print(&t)).unwrap();
                    improved = Some(t);
                    println!("better {best} via rule {}", r.name);
                }
            }
        }
        match improved {
            Some(t) => {
                table = t;
                println!("{}", lrc::rules::print(&table));
            }
            None => break,
        }
    }
    std::fs::write("/tmp/search_best.lr", lrc::rules::print(&table)).unwrap();
}
