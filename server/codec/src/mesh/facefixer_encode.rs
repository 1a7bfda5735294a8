//! Face Fixer encoder (spec §3.1–§3.3): one traversal per component, producing the forward
//! label sequence, the order in which vertices are closed and the gate of every face label.

use super::error::{Refusal, RefusalKind};
use super::labels::Label;
use super::prepare::{Prepared, NONE};

pub struct FfEncoded {
    /// Forward labels (the stored stream is this reversed).
    pub labels: Vec<Label>,
    /// Closed vertices in closing order. An E pushes `dest` then `origin`, so reading the
    /// list backwards hands out ids to `origin` then `dest` (spec §3.6).
    pub closed: Vec<u32>,
    /// The gate half-edge of each F label, in forward order.
    pub f_gates: Vec<u32>,
    pub components: u32,
}

struct Loops {
    succ: Vec<u32>,
    pred: Vec<u32>,
    loop_of: Vec<u32>,
    len: Vec<u32>,
}

impl Loops {
    /// Gives every element of the cyclic loop through `start` the loop id `id`.
    fn relabel_cycle(&mut self, start: u32, id: u32) {
        let mut e = start;
        loop {
            self.loop_of[e as usize] = id;
            e = self.succ[e as usize];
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
        self.succ[a as usize] = b;
        self.pred[b as usize] = a;
    }
}

pub fn encode(p: &Prepared) -> Result<FfEncoded, Refusal> {
    let nh = p.origin.len();
    let nf = p.num_faces_total() as usize;
    let mut processed = vec![false; nf];
    let mut lp = Loops {
        succ: vec![NONE; nh],
        pred: vec![NONE; nh],
        loop_of: vec![NONE; nh],
        len: Vec::new(),
    };
    let mut labels = Vec::with_capacity(nh / 2 + 16);
    let mut closed = Vec::new();
    let mut f_gates = Vec::with_capacity(p.num_real as usize);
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
                    labels.push(Label::H(n));
                } else {
                    labels.push(Label::F(n));
                    f_gates.push(g);
                }
                // Replace g by twin(x_{n-1}), ..., twin(x_1).
                let before = lp.pred[g as usize];
                let after = lp.succ[g as usize];
                lp.loop_of[g as usize] = NONE;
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
            } else if lp.len[active as usize] == 2 && lp.succ[g as usize] == t {
                labels.push(Label::E);
                closed.push(p.dest(g));
                closed.push(p.origin[g as usize]);
                lp.loop_of[g as usize] = NONE;
                lp.loop_of[t as usize] = NONE;
                match stack.pop() {
                    None => break,
                    Some((id, gt)) => {
                        active = id;
                        gate = gt;
                    }
                }
            } else if lp.succ[g as usize] == t {
                labels.push(Label::R);
                closed.push(p.dest(g));
                let pr = lp.pred[g as usize];
                let nx = lp.succ[t as usize];
                lp.link(pr, nx);
                lp.loop_of[g as usize] = NONE;
                lp.loop_of[t as usize] = NONE;
                lp.len[active as usize] -= 2;
                gate = pr;
            } else if lp.pred[g as usize] == t {
                labels.push(Label::L);
                closed.push(p.origin[g as usize]);
                let pr = lp.pred[t as usize];
                let nx = lp.succ[g as usize];
                lp.link(pr, nx);
                lp.loop_of[g as usize] = NONE;
                lp.loop_of[t as usize] = NONE;
                lp.len[active as usize] -= 2;
                gate = pr;
            } else if lp.loop_of[t as usize] == active {
                labels.push(Label::S);
                let total = lp.len[active as usize];
                let xs = lp.succ[g as usize]; // X = xs .. pred(t)
                let ys = lp.succ[t as usize]; // Y = ys .. pred(g)
                let xe = lp.pred[t as usize];
                let ye = lp.pred[g as usize];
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
                    a = lp.succ[a as usize];
                    b = lp.succ[b as usize];
                    steps += 1;
                };
                let short_len = steps;
                let long_len = total - 2 - short_len;
                lp.link(xe, xs);
                lp.link(ye, ys);
                lp.loop_of[g as usize] = NONE;
                lp.loop_of[t as usize] = NONE;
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
                let pos = stack.iter().rposition(|&(id, _)| id == b_id).ok_or_else(|| {
                    Refusal::new(RefusalKind::Internal, "Face Fixer: a twin is in no loop")
                })?;
                let depth = (stack.len() - 1 - pos) as u32;
                let (_, b_gate) = stack.remove(pos);
                let l = lp.len[b_id as usize];
                let mut k = 0u32;
                let mut e = b_gate;
                while e != t {
                    e = lp.succ[e as usize];
                    k += 1;
                }
                labels.push(Label::M { depth, offset: k, len: l });
                let gs = lp.succ[g as usize];
                let gp = lp.pred[g as usize];
                let ts = lp.succ[t as usize];
                let tp = lp.pred[t as usize];
                lp.loop_of[g as usize] = NONE;
                lp.loop_of[t as usize] = NONE;
                // Relabel B minus t.
                let mut e = ts;
                while e != t {
                    lp.loop_of[e as usize] = active;
                    e = lp.succ[e as usize];
                }
                lp.link(gp, ts);
                lp.link(tp, gs);
                lp.len[active as usize] += l - 2;
                gate = gp;
            }
        }
    }
    Ok(FfEncoded { labels, closed, f_gates, components })
}

