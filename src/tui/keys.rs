//! The one binding table. The key handler ([`lookup`]), the help overlay and the key-hint bar
//! are all generated from [`BINDINGS`], so what the screen says is what the keys do.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::{Action, Step};

/// Where a binding applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Everywhere, even in prompts and the help overlay.
    Always,
    /// On the main screen, whichever pane has the focus.
    Main,
    /// The design pane has the focus.
    Design,
    /// The Pareto pane has the focus.
    Pareto,
    /// Typing a value or a path.
    Prompt,
    /// Asked whether to quit with unsaved changes.
    Confirm,
    /// The help overlay is open.
    Help,
    /// Offered the unsaved design kept in a recovery file.
    Recover,
}

impl Scope {
    /// Heading of the scope in the help overlay.
    pub fn heading(self) -> &'static str {
        match self {
            Scope::Always => "Anywhere",
            Scope::Main => "Main screen",
            Scope::Design => "Design pane",
            Scope::Pareto => "Pareto pane",
            Scope::Prompt => "Typing a value or a path",
            Scope::Confirm => "Quit with unsaved changes?",
            Scope::Help => "Help or message log",
            Scope::Recover => "Unsaved design found",
        }
    }

    /// Every scope, in the order the help overlay lists them.
    pub const ALL: [Scope; 8] = [
        Scope::Design,
        Scope::Pareto,
        Scope::Main,
        Scope::Prompt,
        Scope::Confirm,
        Scope::Recover,
        Scope::Help,
        Scope::Always,
    ];
}

/// One key: a code and the modifiers that must be held (Shift is ignored for characters,
/// whose case already says it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The key.
    pub code: KeyCode,
    /// Modifiers that must be held.
    pub mods: KeyModifiers,
}

const fn plain(code: KeyCode) -> Key {
    Key {
        code,
        mods: KeyModifiers::NONE,
    }
}

const fn ch(c: char) -> Key {
    plain(KeyCode::Char(c))
}

const fn shift(code: KeyCode) -> Key {
    Key {
        code,
        mods: KeyModifiers::SHIFT,
    }
}

const fn alt(code: KeyCode) -> Key {
    Key {
        code,
        mods: KeyModifiers::ALT,
    }
}

const fn ctrl(c: char) -> Key {
    Key {
        code: KeyCode::Char(c),
        mods: KeyModifiers::CONTROL,
    }
}

/// A binding: its keys (each with the action it triggers, so a pair such as ←/→ shares one
/// row), how they are written on screen, where it applies, the help text and the short word in
/// the hint bar (if it has one there).
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// Keys and what each does.
    pub keys: &'static [(Key, Action)],
    /// The keys as shown in the help, e.g. `←→ hl`.
    pub label: &'static str,
    /// The keys as shown in the hint bar.
    pub hint_keys: &'static str,
    /// Where it applies.
    pub scope: Scope,
    /// Help text.
    pub help: &'static str,
    /// Word in the key-hint bar, if it is shown there.
    pub hint: Option<&'static str>,
}

/// Widest key label in the help overlay, columns.
pub const LABEL_WIDTH: usize = 13;
/// Widest help text in the help overlay, columns.
pub const HELP_WIDTH: usize = 23;

use Action as A;
use KeyCode as K;

/// Every binding of the program.
pub const BINDINGS: &[Binding] = &[
    // Design pane.
    Binding {
        keys: &[
            (plain(K::Up), A::Up),
            (ch('k'), A::Up),
            (plain(K::Down), A::Down),
            (ch('j'), A::Down),
        ],
        label: "↑↓ kj",
        hint_keys: "↑↓",
        scope: Scope::Design,
        help: "select a field",
        hint: Some("field"),
    },
    Binding {
        keys: &[
            (plain(K::Left), A::Adjust(-1, Step::Normal)),
            (ch('h'), A::Adjust(-1, Step::Normal)),
            (plain(K::Right), A::Adjust(1, Step::Normal)),
            (ch('l'), A::Adjust(1, Step::Normal)),
        ],
        label: "←→ hl",
        hint_keys: "←→",
        scope: Scope::Design,
        help: "decrease / increase",
        hint: Some("adjust"),
    },
    Binding {
        keys: &[
            (shift(K::Left), A::Adjust(-1, Step::Coarse)),
            (ch('H'), A::Adjust(-1, Step::Coarse)),
            (shift(K::Right), A::Adjust(1, Step::Coarse)),
            (ch('L'), A::Adjust(1, Step::Coarse)),
        ],
        label: "Shift+←→ HL",
        hint_keys: "HL",
        scope: Scope::Design,
        help: "coarse: 10 steps",
        hint: None,
    },
    Binding {
        keys: &[
            (alt(K::Left), A::Adjust(-1, Step::Fine)),
            (ch(','), A::Adjust(-1, Step::Fine)),
            (alt(K::Right), A::Adjust(1, Step::Fine)),
            (ch('.'), A::Adjust(1, Step::Fine)),
        ],
        label: "Alt+←→ ,.",
        hint_keys: ",.",
        scope: Scope::Design,
        help: "fine: 1/10 step",
        hint: None,
    },
    Binding {
        keys: &[(plain(K::Enter), A::StartEdit)],
        label: "Enter",
        hint_keys: "Enter",
        scope: Scope::Design,
        help: "type an exact value",
        hint: Some("type"),
    },
    // Pareto pane.
    Binding {
        keys: &[
            (plain(K::Left), A::Up),
            (ch('h'), A::Up),
            (plain(K::Up), A::Up),
            (ch('k'), A::Up),
            (plain(K::Right), A::Down),
            (ch('l'), A::Down),
            (plain(K::Down), A::Down),
            (ch('j'), A::Down),
        ],
        label: "←→↑↓ hljk",
        hint_keys: "←→",
        scope: Scope::Pareto,
        help: "faster / slower point",
        hint: Some("move"),
    },
    Binding {
        keys: &[
            (plain(K::Home), A::First),
            (ch('g'), A::First),
            (plain(K::End), A::Last),
            (ch('G'), A::Last),
        ],
        label: "Home End gG",
        hint_keys: "",
        scope: Scope::Pareto,
        help: "fastest / slowest point",
        hint: None,
    },
    Binding {
        keys: &[(plain(K::Enter), A::Pick)],
        label: "Enter",
        hint_keys: "Enter",
        scope: Scope::Pareto,
        help: "load point into design",
        hint: Some("load"),
    },
    // Main screen.
    Binding {
        keys: &[
            (plain(K::Tab), A::FocusNext),
            (plain(K::BackTab), A::FocusPrev),
        ],
        label: "Tab Shift+Tab",
        hint_keys: "Tab",
        scope: Scope::Main,
        help: "design ⇄ Pareto pane",
        hint: Some("pane"),
    },
    Binding {
        keys: &[(ch('s'), A::Save)],
        label: "s",
        hint_keys: "s",
        scope: Scope::Main,
        help: "save into mission file",
        hint: Some("save"),
    },
    Binding {
        keys: &[(ch('v'), A::CycleView)],
        label: "v",
        hint_keys: "v",
        scope: Scope::Main,
        help: "view: charts/map/dive",
        hint: Some("view"),
    },
    Binding {
        keys: &[(ch('S'), A::SaveAs)],
        label: "S",
        hint_keys: "",
        scope: Scope::Main,
        help: "save to a new file",
        hint: None,
    },
    Binding {
        keys: &[(ch('e'), A::WriteSheet)],
        label: "e",
        hint_keys: "e",
        scope: Scope::Main,
        help: "write pre-dive sheet",
        hint: Some("sheet"),
    },
    Binding {
        keys: &[(ch('r'), A::RecomputePareto)],
        label: "r",
        hint_keys: "",
        scope: Scope::Main,
        help: "recompute Pareto set",
        hint: None,
    },
    Binding {
        keys: &[(ch('c'), A::CycleChart)],
        label: "c",
        hint_keys: "c",
        scope: Scope::Main,
        help: "chart: depth/speed/both",
        hint: Some("chart"),
    },
    Binding {
        keys: &[(ch('o'), A::OpenStations)],
        label: "o",
        hint_keys: "o",
        scope: Scope::Main,
        help: "station list (cruise)",
        hint: None,
    },
    Binding {
        keys: &[(ch('m'), A::ToggleModel)],
        label: "m",
        hint_keys: "m",
        scope: Scope::Main,
        help: "model: paper/calibrated",
        hint: Some("model"),
    },
    Binding {
        keys: &[(ch('t'), A::ToggleMapQuantity)],
        label: "t",
        hint_keys: "",
        scope: Scope::Main,
        help: "map: time / subsidence",
        hint: None,
    },
    Binding {
        keys: &[(ch('?'), A::ToggleHelp), (plain(K::F(1)), A::ToggleHelp)],
        label: "? F1",
        hint_keys: "?",
        scope: Scope::Main,
        help: "this help",
        hint: Some("help"),
    },
    Binding {
        keys: &[(ch('M'), A::ToggleLog)],
        label: "M",
        hint_keys: "",
        scope: Scope::Main,
        help: "messages, notes, dive",
        hint: None,
    },
    Binding {
        keys: &[(ch('q'), A::Quit)],
        label: "q",
        hint_keys: "q",
        scope: Scope::Main,
        help: "quit (asks if unsaved)",
        hint: Some("quit"),
    },
    // Prompts.
    Binding {
        keys: &[(plain(K::Enter), A::Submit)],
        label: "Enter",
        hint_keys: "Enter",
        scope: Scope::Prompt,
        help: "apply value / save",
        hint: Some("apply"),
    },
    Binding {
        keys: &[(plain(K::Esc), A::Cancel)],
        label: "Esc",
        hint_keys: "Esc",
        scope: Scope::Prompt,
        help: "cancel, change nothing",
        hint: Some("cancel"),
    },
    Binding {
        keys: &[(plain(K::Backspace), A::Backspace)],
        label: "Backspace",
        hint_keys: "Bksp",
        scope: Scope::Prompt,
        help: "delete last character",
        hint: Some("delete"),
    },
    // Quit confirmation.
    Binding {
        keys: &[(ch('y'), A::QuitDiscard)],
        label: "y",
        hint_keys: "y",
        scope: Scope::Confirm,
        help: "quit, discard changes",
        hint: Some("quit, discard"),
    },
    Binding {
        keys: &[(ch('s'), A::SaveAndQuit)],
        label: "s",
        hint_keys: "s",
        scope: Scope::Confirm,
        help: "save, then quit",
        hint: Some("save & quit"),
    },
    Binding {
        keys: &[(ch('n'), A::Cancel), (plain(K::Esc), A::Cancel)],
        label: "n Esc",
        hint_keys: "n",
        scope: Scope::Confirm,
        help: "stay",
        hint: Some("stay"),
    },
    // Recovery offer.
    Binding {
        keys: &[(plain(K::Enter), A::Restore)],
        label: "Enter",
        hint_keys: "Enter",
        scope: Scope::Recover,
        help: "restore that design",
        hint: Some("restore"),
    },
    Binding {
        keys: &[(ch('d'), A::Discard)],
        label: "d",
        hint_keys: "d",
        scope: Scope::Recover,
        help: "delete the recovery",
        hint: Some("discard"),
    },
    Binding {
        keys: &[(plain(K::Esc), A::Cancel)],
        label: "Esc",
        hint_keys: "Esc",
        scope: Scope::Recover,
        help: "decide next time",
        hint: Some("later"),
    },
    // Help overlay.
    Binding {
        keys: &[
            (ch('?'), A::ToggleHelp),
            (plain(K::F(1)), A::ToggleHelp),
            (plain(K::Esc), A::ToggleHelp),
            (ch('q'), A::ToggleHelp),
            (ch('M'), A::ToggleHelp),
        ],
        label: "? Esc q M",
        hint_keys: "Esc",
        scope: Scope::Help,
        help: "close the overlay",
        hint: Some("close"),
    },
    // Anywhere.
    Binding {
        keys: &[(ctrl('c'), A::Interrupt)],
        label: "Ctrl+C",
        hint_keys: "",
        scope: Scope::Always,
        help: "quit (twice if unsaved)",
        hint: None,
    },
];

fn normalize(code: KeyCode, mods: KeyModifiers) -> KeyModifiers {
    let mut m = mods & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
    if matches!(code, KeyCode::Char(_) | KeyCode::BackTab) {
        m.remove(KeyModifiers::SHIFT);
    }
    m
}

impl Key {
    /// Whether the key event is this key.
    pub fn matches(&self, ev: &KeyEvent) -> bool {
        self.code == ev.code && normalize(self.code, self.mods) == normalize(ev.code, ev.modifiers)
    }
}

/// The scopes active in order of precedence: the context's own first, then the general ones.
pub fn active_scopes(context: Scope) -> &'static [Scope] {
    match context {
        Scope::Design => &[Scope::Always, Scope::Design, Scope::Main],
        Scope::Pareto => &[Scope::Always, Scope::Pareto, Scope::Main],
        Scope::Main => &[Scope::Always, Scope::Main],
        Scope::Prompt => &[Scope::Always, Scope::Prompt],
        Scope::Confirm => &[Scope::Always, Scope::Confirm],
        Scope::Help => &[Scope::Always, Scope::Help],
        Scope::Recover => &[Scope::Always, Scope::Recover],
        Scope::Always => &[Scope::Always],
    }
}

/// The action bound to `ev` in `context`, if any.
pub fn lookup(context: Scope, ev: &KeyEvent) -> Option<Action> {
    active_scopes(context).iter().find_map(|scope| {
        in_scope(*scope).find_map(|b| {
            b.keys
                .iter()
                .find(|(k, _)| k.matches(ev))
                .map(|(_, action)| *action)
        })
    })
}

/// Whether the binding triggers `action` with one of its keys.
pub fn triggers(b: &Binding, action: Action) -> bool {
    b.keys.iter().any(|(_, a)| *a == action)
}

/// The bindings shown in the hint bar for `context`, its own scope first.
pub fn hints(context: Scope) -> Vec<&'static Binding> {
    let mut out = Vec::new();
    let order: Vec<Scope> = match context {
        Scope::Design | Scope::Pareto => vec![context, Scope::Main],
        other => vec![other],
    };
    for scope in order {
        for b in BINDINGS.iter().filter(|b| b.scope == scope) {
            if b.hint.is_some() {
                out.push(b);
            }
        }
    }
    out
}

/// The bindings of one scope, in table order, for the help overlay.
pub fn in_scope(scope: Scope) -> impl Iterator<Item = &'static Binding> {
    BINDINGS.iter().filter(move |b| b.scope == scope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crossterm::event::KeyEventKind;

    fn ev(code: KeyCode, mods: KeyModifiers) -> KeyEvent {
        KeyEvent::new_with_kind(code, mods, KeyEventKind::Press)
    }

    #[test]
    fn no_key_is_bound_twice_in_one_context() {
        for context in [
            Scope::Design,
            Scope::Pareto,
            Scope::Prompt,
            Scope::Confirm,
            Scope::Help,
            Scope::Recover,
        ] {
            let mut seen: Vec<Key> = Vec::new();
            for scope in active_scopes(context) {
                for b in in_scope(*scope) {
                    for (k, _) in b.keys {
                        assert!(
                            !seen.contains(k),
                            "{k:?} bound twice in {context:?} ({})",
                            b.help
                        );
                        seen.push(*k);
                    }
                }
            }
        }
    }

    #[test]
    fn shift_and_case_and_ctrl_c() {
        assert_eq!(
            lookup(Scope::Design, &ev(KeyCode::Char('L'), KeyModifiers::SHIFT)),
            Some(Action::Adjust(1, Step::Coarse))
        );
        assert_eq!(
            lookup(Scope::Design, &ev(KeyCode::Right, KeyModifiers::SHIFT)),
            Some(Action::Adjust(1, Step::Coarse))
        );
        assert_eq!(
            lookup(Scope::Design, &ev(KeyCode::Right, KeyModifiers::NONE)),
            Some(Action::Adjust(1, Step::Normal))
        );
        assert_eq!(
            lookup(
                Scope::Prompt,
                &ev(KeyCode::Char('c'), KeyModifiers::CONTROL)
            ),
            Some(Action::Interrupt)
        );
        assert_eq!(
            lookup(Scope::Prompt, &ev(KeyCode::Char('q'), KeyModifiers::NONE)),
            None,
            "q is text in a prompt"
        );
        assert_eq!(
            lookup(Scope::Pareto, &ev(KeyCode::BackTab, KeyModifiers::SHIFT)),
            Some(Action::FocusPrev)
        );
        assert_eq!(
            lookup(Scope::Pareto, &ev(KeyCode::Enter, KeyModifiers::NONE)),
            Some(Action::Pick)
        );
        assert_eq!(
            lookup(Scope::Design, &ev(KeyCode::Enter, KeyModifiers::NONE)),
            Some(Action::StartEdit)
        );
    }

    #[test]
    fn help_texts_fit_the_overlay_columns() {
        for b in BINDINGS {
            assert!(b.label.chars().count() <= LABEL_WIDTH, "{}", b.label);
            assert!(b.help.chars().count() <= HELP_WIDTH, "{}", b.help);
        }
    }

    #[test]
    fn every_scope_has_help_and_the_bar_has_quit_and_help() {
        for s in Scope::ALL {
            assert!(in_scope(s).count() > 0, "{s:?} has no bindings");
        }
        let bar: Vec<(&str, Option<&str>)> = hints(Scope::Design)
            .iter()
            .map(|b| (b.hint_keys, b.hint))
            .collect();
        assert!(bar.contains(&("q", Some("quit"))));
        assert!(bar.contains(&("?", Some("help"))));
        assert_eq!(bar[0], ("↑↓", Some("field")), "own scope first");
    }
}
