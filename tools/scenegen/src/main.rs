//! `wrl-scenegen --sample OUT` writes the sample scene; `wrl-scenegen --ifs BYTES OUT [--seed N]`
//! writes a big IndexedFaceSet scene of about BYTES bytes (suffixes K, M, G are powers of 1000).

use std::process::ExitCode;

const USAGE: &str = "usage:\n  wrl-scenegen --sample OUT\n  wrl-scenegen --ifs BYTES OUT [--seed N]\n\nBYTES may end in K, M or G (powers of 1000), e.g. 50M.";

fn parse_size(s: &str) -> Option<usize> {
    let s = s.trim();
    let upper = s.to_ascii_uppercase();
    let upper = upper.strip_suffix('B').unwrap_or(&upper);
    let (digits, mult) = match upper.chars().last()? {
        'K' => (&upper[..upper.len() - 1], 1_000),
        'M' => (&upper[..upper.len() - 1], 1_000_000),
        'G' => (&upper[..upper.len() - 1], 1_000_000_000),
        _ => (upper, 1),
    };
    let value: f64 = digits.parse().ok()?;
    (value >= 0.0).then_some((value * mult as f64) as usize)
}

fn run(args: &[String]) -> Result<(), String> {
    let mut seed = 1u64;
    let mut rest: Vec<&str> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--seed" {
            let v = args.get(i + 1).ok_or("--seed needs a value")?;
            seed = v.parse().map_err(|_| format!("bad seed {v:?}"))?;
            i += 2;
        } else {
            rest.push(&args[i]);
            i += 1;
        }
    }
    let (bytes, out) = match rest.as_slice() {
        ["--sample", out] => (wrl_scenegen::sample_scene(), *out),
        ["--ifs", size, out] => {
            let size = parse_size(size).ok_or_else(|| format!("bad size {size:?}"))?;
            (wrl_scenegen::ifs_scene(size, seed), *out)
        }
        ["-h" | "--help"] => {
            println!("{USAGE}");
            return Ok(());
        }
        _ => return Err(USAGE.to_string()),
    };
    std::fs::write(out, &bytes).map_err(|e| format!("cannot write {out}: {e}"))?;
    eprintln!("wrote {} bytes to {out}", bytes.len());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes() {
        assert_eq!(parse_size("50M"), Some(50_000_000));
        assert_eq!(parse_size("50MB"), Some(50_000_000));
        assert_eq!(parse_size("1.5k"), Some(1_500));
        assert_eq!(parse_size("1234"), Some(1234));
        assert_eq!(parse_size("x"), None);
    }
}
