#!/usr/bin/env python3
"""The whole stress corpus: the suite and every held-out set, run with
scripts/stress.py one set after another, and two such runs compared.

  python3 scripts/stress-corpus.py run OUT [--csmfrac build/csmfrac]
        [--settings LIST] [--skip SET,...] [--set KEY=VALUE ...]
  python3 scripts/stress-corpus.py summary OUT
  python3 scripts/stress-corpus.py compare BEFORE AFTER [--settings ...]

run writes OUT/<set>.json (stress.py's report), OUT/<set>.txt (its table)
and OUT/<set>/ (the runs) for the suite ("suite") and each held-out set
("heldout", "heldout2", ... in the order of their numbers). --settings
is a comma-separated list (default: every setting of each suite file).
--skip leaves sets out: a held-out set kept back as the unseen check of
a change must not be run before the change is settled
(scenes/stress/README.md). --set is passed to every run. A set's old
report in OUT is removed before it runs, so a run that writes none is an
error, never a stale result.

summary prints, per setting, the runs and passes and the failures by
class. compare prints every run whose outcome (pass, or its failures)
changed between two corpus runs, then the passes per setting over the
runs both have. Neither runs anything, and both count the runs only:
the checks across runs (break spread, sweeps agree) are in each set's
OUT/<set>.cross.json and its table."""
import argparse
import collections
import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STRESS = ROOT / 'scenes' / 'stress'


def suites(skip):
    """(name, suite file) of the suite and every held-out set, in order."""
    def number(name):
        digits = re.sub(r'\D', '', name)
        return int(digits) if digits else 1  # "heldout" is the first
    found = [('suite', STRESS / 'suite.json')]
    found += sorted(((p.parent.name, p) for p in STRESS.glob('heldout*/suite.json')), key=lambda np: number(np[0]))
    return [(name, path) for name, path in found if name not in skip]


def run(args):
    out = Path(args.out)
    skip = {s for s in args.skip.split(',') if s}
    unknown = skip - {name for name, _ in suites(set())}
    if unknown:
        sys.exit('stress-corpus.py: --skip names no set: %s' % ', '.join(sorted(unknown)))
    out.mkdir(parents=True, exist_ok=True)
    for name, path in suites(skip):
        for old in (out / (name + '.json'), out / (name + '.cross.json')):
            old.unlink(missing_ok=True)
        cmd = [sys.executable, str(ROOT / 'scripts' / 'stress.py'), '--csmfrac', args.csmfrac, '--suite', str(path),
               '--out', str(out / name), '--json', str(out / (name + '.json'))]
        if args.settings:
            cmd += ['--settings', args.settings]
        for s in args.set:
            cmd += ['--set', s]
        print('stress-corpus.py: %s' % name, file=sys.stderr, flush=True)
        with open(out / (name + '.txt'), 'w') as table:
            # stress.py exits 1 when a run fails: that is a result, not an error.
            subprocess.run(cmd, stdout=table, stderr=subprocess.STDOUT, check=False)
        if not (out / (name + '.json')).exists():
            sys.exit('stress-corpus.py: %s wrote no report (see %s)' % (name, out / (name + '.txt')))


def load(folder):
    """{(set, scene, setting): run} of a corpus run's reports."""
    runs = {}
    for report in sorted(Path(folder).glob('*.json')):
        if report.name.endswith('.cross.json'):
            continue
        try:
            for r in json.loads(report.read_text()):
                r.setdefault('fails', [])
                runs[(report.stem, r['scene'], r['setting'])] = r
        except (ValueError, TypeError, KeyError, AttributeError):
            sys.exit('stress-corpus.py: %s: not a stress.py report' % report)
    if not runs:
        sys.exit('stress-corpus.py: no reports in %s' % folder)
    return runs


def outcome(r):
    return ','.join(r['fails']) if r['fails'] else 'PASS'


def shape(r):
    """Cuts and pieces of a run, or what stopped it."""
    if 'cuts' not in r:
        return 'no result'
    return '%d cuts, %d pieces' % (r['cuts'], r['pieces'])


def summary(args):
    runs = load(args.out)
    total, passed, classes = collections.Counter(), collections.Counter(), collections.defaultdict(collections.Counter)
    for (_, _, setting), r in runs.items():
        total[setting] += 1
        passed[setting] += not r['fails']
        for f in r['fails']:
            classes[setting][f.split(':')[0]] += 1
    for setting in sorted(total):
        fails = ', '.join('%s %d' % kv for kv in sorted(classes[setting].items()))
        print('%-8s %3d of %3d pass%s' % (setting, passed[setting], total[setting], ('; ' + fails) if fails else ''))


def compare(args):
    before, after = load(args.before), load(args.after)
    wanted = {s for s in args.settings.split(',') if s}
    have = {k[2] for k in before} | {k[2] for k in after}
    if wanted - have:
        sys.exit('stress-corpus.py: --settings names a setting neither run has: %s (they have %s)' % (
            ', '.join(sorted(wanted - have)), ', '.join(sorted(have))))
    common = sorted(k for k in before if k in after and (not wanted or k[2] in wanted))
    if not common:
        sys.exit('stress-corpus.py: the two runs have no run in common')
    passes = collections.defaultdict(lambda: [0, 0, 0])
    for key in common:
        a, b = before[key], after[key]
        p = passes[key[2]]
        p[0] += 1
        p[1] += not a['fails']
        p[2] += not b['fails']
        if outcome(a) != outcome(b):
            print('%-10s %-30s %-8s %s (%s) -> %s (%s)' % (key[0], key[1], key[2], outcome(a), shape(a), outcome(b),
                                                         shape(b)))
    for setting in sorted(passes):
        n, a, b = passes[setting]
        print('%-8s passes %d -> %d of %d' % (setting, a, b, n))
    def counted(k):
        return not wanted or k[2] in wanted
    only = len([k for k in after if k not in before and counted(k)]) + \
        len([k for k in before if k not in after and counted(k)])
    if only:
        print('(left out: %d run%s in one corpus run only)' % (only, '' if only == 1 else 's'))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = ap.add_subparsers(dest='command', required=True)
    r = sub.add_parser('run')
    r.add_argument('out')
    r.add_argument('--csmfrac', default=str(ROOT / 'build' / 'csmfrac'))
    r.add_argument('--settings', default='')
    r.add_argument('--skip', default='')
    r.add_argument('--set', action='append', default=[], metavar='KEY=VALUE')
    s = sub.add_parser('summary')
    s.add_argument('out')
    c = sub.add_parser('compare')
    c.add_argument('before')
    c.add_argument('after')
    c.add_argument('--settings', default='')
    args = ap.parse_args()
    {'run': run, 'summary': summary, 'compare': compare}[args.command](args)


if __name__ == '__main__':
    main()
