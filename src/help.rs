//! The examples that end `gaitlab --help` and each command's help (clap's `after_help`), and so
//! the generated reference `docs/cli.md`. Each block is indented by four spaces after a blank
//! line, so that it reads as a list in a terminal and as a code block in Markdown.

pub const GAITLAB: &str = "\
Examples:

    gaitlab                              # = gaitlab compare: both controllers, 3 terrains, real plant → recordings/
    rerun recordings/compare-*.rrd       # look at them (pip install rerun-sdk==0.36.3)
    gaitlab evaluate --preset quick      # held-out evaluation in about a minute → recordings/evaluate/report.md
    gaitlab reproduce --preset quick     # the paper's section 6, small → recordings/reproduce/report.md

Every command's flags: gaitlab <command> --help, or docs/cli.md.";

pub const MODEL: &str = "\
Examples:

    gaitlab model                        # the built-in biped (assets/biped.urdf): 18 joints, 3.12 kg
    gaitlab model --json | head          # the same as JSON";

pub const SIMULATE: &str = "\
Examples:

    gaitlab simulate                                    # pid on flat, whole walk, real plant, stabiliser on; prints the metrics
    gaitlab simulate --terrain stairs-up --controller anffopid --out up.rrd
    gaitlab simulate --controller mciwo-nn --seed 3 --plant ideal --balance off --metrics m.json";

pub const TRAIN: &str = "\
Examples:

    gaitlab train --controller anffopid --out w.json    # ISMA, 10 × 10 evaluations, seed 1, all three terrains
    gaitlab train --controller mciwo-nn --optimizer mciwo --population 30 --iterations 50 --out w.json
    gaitlab simulate --controller anffopid --weights w.json --out w.rrd   # then walk with the weights";

pub const OPTIMIZERS: &str = "\
Examples:

    gaitlab optimizers --preset quick    # 2 runs × 6 optimisers (the paper's five, CMA-ES) in seconds → recordings/optimizers/
    gaitlab optimizers                   # preset default: 5 runs, 10 × 10 evaluations, minutes
    gaitlab optimizers --benchmark --function shifted-f9 --dim 10   # F9 only; prints a table, writes nothing";

pub const COMPARE: &str = "\
Examples:

    gaitlab compare                      # 3 terrains → recordings/compare-<terrain>.rrd and the metrics table
    gaitlab compare --terrain stairs-up --out up.rrd --metrics up.json
    gaitlab compare --terrain flat --spawn                 # stream to a new viewer instead of a file
    gaitlab compare --urdf my.urdf --weights anffopid=a.json --weights mciwo-nn=m.json   # weights trained for my.urdf";

pub const REPRODUCE: &str = "\
Examples:

    gaitlab reproduce --preset quick     # in about a minute → recordings/reproduce/report.md, figures, recordings
    gaitlab reproduce                    # preset default: minutes; decides the claims on held-out episodes
    gaitlab reproduce --preset paper --out /shared/r --shard 0/10   # one of 10 shards; then gaitlab merge /shared/r";

pub const MERGE: &str = "\
Examples:

    gaitlab merge /shared/opt            # every shard done: the outputs, into /shared/opt
    gaitlab merge /shared/opt --out here # the same files, elsewhere";

pub const SLURM: &str = "\
Examples:

    gaitlab slurm optimizers --preset paper --array-size 30 --time 01:00:00 --out /shared/opt   # prints the sbatch command
    gaitlab slurm evaluate --preset paper --array-size 20 --out /shared/eval --submit           # submits; 1 CPU per task
    bash /shared/opt/slurm/submit.sh     # after a timeout: runs only the missing units";

pub const SLURM_OPTIMIZERS: &str = "\
Examples:

    gaitlab slurm optimizers --preset paper --array-size 30 --out /shared/opt    # preset default unless given
    gaitlab slurm optimizers --preset quick --array-size 4 --submit              # → recordings/optimizers";

pub const SLURM_REPRODUCE: &str = "\
Examples:

    gaitlab slurm reproduce --preset paper --array-size 50 --time 02:00:00 --out /shared/r
    gaitlab slurm reproduce --preset quick --array-size 4 --submit               # → recordings/reproduce";

pub const SLURM_EVALUATE: &str = "\
Examples:

    gaitlab slurm evaluate --preset paper --array-size 20 --time 01:00:00 --out /shared/eval
    gaitlab slurm evaluate --preset quick --scenario nominal --terrain flat --array-size 4 --submit";

pub const EVALUATE: &str = "\
Examples:

    gaitlab evaluate --preset quick      # 3 controllers, 1 training run each, every scenario → recordings/evaluate/
    gaitlab evaluate                     # preset default: 5 training runs, 6 490 episodes, minutes
    gaitlab evaluate --controller anffopid --controller mciwo-nn --scenario push --terrain flat --episodes 40";

pub const BENCH: &str = "\
Examples:

    cargo run --release -- bench         # the release build: timings of the dev profile are not comparable
    gaitlab bench --json > bench.json";
