"""Smoke-test benchmarks/gait_optimize.py: it runs with --quick and ends in its summary line."""

import os
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_gait_optimize_benchmark_quick():
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(filter(None, [str(ROOT), env.get('PYTHONPATH')]))
    result = subprocess.run([sys.executable, str(ROOT / 'benchmarks' / 'gait_optimize.py'),
                             '--quick'], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=240)
    assert result.returncode == 0, result.stdout + result.stderr
    seconds, ratio = r'\d+\.\d{2} s', r'\d+\.\d{2}'
    pattern = (rf'gait optimize 3 links K=1: displacement {seconds}, efficiency {seconds} '
               rf'\(target 60 s\); cycle with/without gradient: {ratio}')
    assert re.fullmatch(pattern, result.stdout.strip().splitlines()[-1]), result.stdout
