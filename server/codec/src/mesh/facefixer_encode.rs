//! Face Fixer encoder (spec §3.1–§3.3): one traversal per component, producing the forward
//! label sequence, the order in which vertices are closed and the gate of every face label.

use super::error::{Refusal, RefusalKind};
use super::labels::Label;
use super::prepare::{Prepared, NONE};

/// `loop_of` of a half-edge that is in no loop.
const NO_LOOP: u32 = 0;

pub struct FfEncoded {
    /// The stored stream: the forward labels reversed, as integer codes (spec §4.1). It is
    /// written directly, without a vector of labels.
    pub stream: Vec<i32>,
    /// Closed vertices in closing order. An E pushes `dest` then `origin`, so reading the
    /// list backwards hands out ids to `origin` then `dest` (spec §3.6).
    pub closed: Vec<u32>,
    /// The gate half-edge of each F label, in forward order.
    pub f_gates: Vec<u32>,
    /// The gate half-edge of each H label, in forward order.
    pub h_gates: Vec<u32>,
    pub components: u32,
}

/// The loop neighbours of a half-edge (one record, so that a step touches one cache line).
#[derive(Clone, Copy)]
struct El {
    succ: u32,
    pred: u32,
}

struct Loops {
    el: Vec<El>,
    loop_of: Vec<u32>,
    len: Vec<u32>,
}

impl Loops {
    /// Gives every element of the cyclic loop through `start` the loop id `id`.
    fn relabel_cycle(&mut self, start: u32, id: u32) {
        let mut e = start;
        loop {
            self.loop_of[e as usize] = id;
            e = self.el[e as usize].succ;
            if e == start {
                break;
            }
        }
    }
    fn new_loop(&mut self, len: u32) -> u32 {
        self.len.push(len);
        (self.len.len() - 1) as u32
    }
    #[inline]
    fn link(&mut self, a: u32, b: u32) {
        self.el[a as usize].succ = b;
        self.el[b as usize].pred = a;
    }
}

/// Appends a label's codes backwards (so that reversing the whole vector gives the stream).
#[inline]
fn push_reversed(codes: &mut Vec<i32>, l: Label) {
    match l {
        Label::M { depth, offset, len } => {
            codes.extend_from_slice(&[len as i32, offset as i32, depth as i32, -2])
        }
        _ => l.push_code(codes),
    }
}

pub fn encode(p: &Prepared) -> Result<FfEncoded, Refusal> {
    let nh = p.origin.len();
    let nf = p.num_faces_total() as usize;
    let mut processed = vec![false; nf];
    // Loop ids start at 1: loop 0 is a dummy, so that "in no loop" is 0 and the loop_of array
    // comes zeroed from the allocator.
    let mut lp = Loops {
        el: vec![
            El {
                succ: NONE,
                pred: NONE
            };
            nh
        ],
        loop_of: vec![NO_LOOP; nh],
        len: vec![0],
    };
    // Codes in forward order, each label's codes backwards; reversed at the end.
    let mut codes: Vec<i32> = Vec::with_capacity(nh / 2 + 16);
    let mut closed = Vec::new();
    let mut f_gates = Vec::with_capacity(p.num_real as usize);
    let mut h_gates = Vec::new();
    let mut components = 0;
    // Stack entries: (loop id, gate).
    let mut stack: Vec<(u32, u32)> = Vec::new();

    for f0 in (0..p.num_real).rev() {
        if processed[f0 as usize] {
            continue;
        }
        components += 1;
        let h0 = p.face_start[f0 as usize];
        let t0 = p.twin[h0 as usize];
        let mut active = lp.new_loop(2);
        lp.link(h0, t0);
        lp.link(t0, h0);
        lp.loop_of[h0 as usize] = active;
        lp.loop_of[t0 as usize] = active;
        let mut gate = h0;
        stack.clear();
        loop {
            let g = gate;
            let t = p.twin[g as usize];
            let f = p.face_of[g as usize];
            if !processed[f as usize] {
                processed[f as usize] = true;
                let n = p.degree(f);
                if p.is_hole(f) {
                    push_reversed(&mut codes, Label::H(n));
                    h_gates.push(g);
                } else {
                    push_reversed(&mut codes, Label::F(n));
                    f_gates.push(g);
                }
                // Replace g by twin(x_{n-1}), ..., twin(x_1).
                let before = lp.el[g as usize].pred;
                let after = lp.el[g as usize].succ;
                lp.loop_of[g as usize] = NO_LOOP;
                let mut last = before;
                // x runs prev(g), prev²(g), ... over the face's half-edge range.
                let (fs, fe) = (p.face_start[f as usize], p.face_start[f as usize + 1]);
                let mut x = g;
                for _ in 1..n {
                    x = if x == fs { fe - 1 } else { x - 1 };
                    let e = p.twin[x as usize];
                    lp.link(last, e);
                    lp.loop_of[e as usize] = active;
                    last = e;
                }
                lp.link(last, after);
                lp.len[active as usize] += n - 2;
                gate = last; // twin(x_1)
            } else if lp.len[active as usize] == 2 && lp.el[g as usize].succ == t {
                push_reversed(&mut codes, Label::E);
                closed.push(p.dest(g));
                closed.push(p.origin[g as usize]);
                lp.loop_of[g as usize] = NO_LOOP;
                lp.loop_of[t as usize] = NO_LOOP;
                match stack.pop() {
                    None => break,
                    Some((id, gt)) => {
                        active = id;
                        gate = gt;
                    }
                }
            } else if lp.el[g as usize].succ == t {
                push_reversed(&mut codes, Label::R);
                closed.push(p.dest(g));
                let pr = lp.el[g as usize].pred;
                let nx = lp.el[t as usize].succ;
                lp.link(pr, nx);
                lp.loop_of[g as usize] = NO_LOOP;
                lp.loop_of[t as usize] = NO_LOOP;
                lp.len[active as usize] -= 2;
                gate = pr;
            } else if lp.el[g as usize].pred == t {
                push_reversed(&mut codes, Label::L);
                closed.push(p.origin[g as usize]);
                let pr = lp.el[t as usize].pred;
                let nx = lp.el[g as usize].succ;
                lp.link(pr, nx);
                lp.loop_of[g as usize] = NO_LOOP;
                lp.loop_of[t as usize] = NO_LOOP;
                lp.len[active as usize] -= 2;
                gate = pr;
            } else if lp.loop_of[t as usize] == active {
                push_reversed(&mut codes, Label::S);
                let total = lp.len[active as usize];
                let xs = lp.el[g as usize].succ; // X = xs .. pred(t)
                let ys = lp.el[t as usize].succ; // Y = ys .. pred(g)
                let xe = lp.el[t as usize].pred;
                let ye = lp.el[g as usize].pred;
                // Find the shorter part by walking both at once.
                let (mut a, mut b) = (xs, ys);
                let mut steps = 0u32;
                let x_shorter = loop {
                    if a == t {
                        break true;
                    }
                    if b == g {
                        break false;
                    }
                    a = lp.el[a as usize].succ;
                    b = lp.el[b as usize].succ;
                    steps += 1;
                };
                let short_len = steps;
                let long_len = total - 2 - short_len;
                lp.link(xe, xs);
                lp.link(ye, ys);
                lp.loop_of[g as usize] = NO_LOOP;
                lp.loop_of[t as usize] = NO_LOOP;
                let new_id = lp.new_loop(0);
                if x_shorter {
                    // X gets the new id and becomes active; Y keeps the old id and is pushed.
                    lp.relabel_cycle(xs, new_id);
                    lp.len[new_id as usize] = short_len;
                    lp.len[active as usize] = long_len;
                    stack.push((active, ye));
                    active = new_id;
                } else {
                    lp.relabel_cycle(ys, new_id);
                    lp.len[new_id as usize] = short_len;
                    lp.len[active as usize] = long_len;
                    stack.push((new_id, ye));
                }
                gate = xe;
            } else {
                // t lies in a stacked loop B.
                let b_id = lp.loop_of[t as usize];
                let pos = stack
                    .iter()
                    .rposition(|&(id, _)| id == b_id)
                    .ok_or_else(|| {
                        Refusal::new(RefusalKind::Internal, "Face Fixer: a twin is in no loop")
                    })?;
                let depth = (stack.len() - 1 - pos) as u32;
                let (_, b_gate) = stack.remove(pos);
                let l = lp.len[b_id as usize];
                let mut k = 0u32;
                let mut e = b_gate;
                while e != t {
                    e = lp.el[e as usize].succ;
                    k += 1;
                }
                push_reversed(
                    &mut codes,
                    Label::M {
                        depth,
                        offset: k,
                        len: l,
                    },
                );
                let gs = lp.el[g as usize].succ;
                let gp = lp.el[g as usize].pred;
                let ts = lp.el[t as usize].succ;
                let tp = lp.el[t as usize].pred;
                lp.loop_of[g as usize] = NO_LOOP;
                lp.loop_of[t as usize] = NO_LOOP;
                // Relabel B minus t.
                let mut e = ts;
                while e != t {
                    lp.loop_of[e as usize] = active;
                    e = lp.el[e as usize].succ;
                }
                lp.link(gp, ts);
                lp.link(tp, gs);
                lp.len[active as usize] += l - 2;
                gate = gp;
            }
        }
    }
    codes.reverse();
    Ok(FfEncoded {
        stream: codes,
        closed,
        f_gates,
        h_gates,
        components,
    })
}
