# Sourced by bench/paper_preset.sh and bench/paper_on_slurm.sh: the paper preset's search at
# one amplitude lives in one place whichever executor runs it (the pool or Slurm), so that a
# run checkpointed by one continues in the other. Needs $top and $amplitude; sets $dir (the
# daemon's working directory), $db and $seed (the committed copy another machine starts from).
case $amplitude in 3cm | 7cm) ;; *) echo "A0: got '$amplitude'; allowed: 3cm or 7cm" >&2; exit 2 ;; esac
dir=$top/var/paper-$amplitude
seed=$top/bench/data/paper_preset_$amplitude.sqlite
db=$dir/db.sqlite
