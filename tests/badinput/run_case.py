#!/usr/bin/env python3
"""One case of the bad-input corpus (tests/badinput/cases.tsv): runs `campaign` on it in
a fresh sandbox and checks that it is refused as documented:

  - the exit code is the one the manifest says (README's exit-code table);
  - every expected text is in what the command printed (the file, line and key);
  - nothing in the sandbox changed: the database (a copy of results/campaign.db), the
    work dir and every other file are byte-identical afterwards, and no file appeared.

Placeholders in the arguments and expected texts: {case} the case file (a copy in the
sandbox), {db} the database, {work} the work dir, {sandbox} the sandbox itself,
{source} the source tree, {semicolon} a ';' (CMake lists split on it). A case file ending in .case is not an input but a recipe the
sandbox is prepared from (see prepare())."""
import argparse, hashlib, os, shlex, shutil, sqlite3, stat, subprocess, sys


def snapshot(folder):
    """relative path -> (kind, mode, sha256) of everything under folder"""
    seen = {}
    for base, dirs, files in os.walk(folder):
        for d in dirs:
            p = os.path.join(base, d)
            seen[os.path.relpath(p, folder)] = ('dir', stat.S_IMODE(os.lstat(p).st_mode), '')
        for f in files:
            p = os.path.join(base, f)
            with open(p, 'rb') as h:
                digest = hashlib.sha256(h.read()).hexdigest()
            seen[os.path.relpath(p, folder)] = ('file', stat.S_IMODE(os.lstat(p).st_mode), digest)
    return seen


def prepare(recipe, sandbox, db):
    """A .case file: lines 'key: value'. Keys: db (a damaged database made from the copy:
    truncate FRACTION | newer-schema | foreign | garbage | empty | directory | delete),
    work (file: the work dir is a file)."""
    for line in open(recipe):
        line = line.strip()
        if not line or line.startswith('#'):
            continue
        key, _, value = line.partition(':')
        key, value = key.strip(), value.strip()
        if key == 'db':
            how = value.split()
            if how[0] == 'truncate':
                size = os.path.getsize(db)
                with open(db, 'r+b') as f:
                    f.truncate(int(size * float(how[1])))
            elif how[0] == 'newer-schema':
                con = sqlite3.connect(db)
                con.execute('PRAGMA user_version = 99')
                con.execute('PRAGMA journal_mode = DELETE')
                con.close()
            elif how[0] == 'foreign':
                os.remove(db)
                con = sqlite3.connect(db)
                con.execute('CREATE TABLE contacts(name TEXT, phone TEXT)')
                con.execute("INSERT INTO contacts VALUES('Ada', '555-0100')")
                con.commit()
                con.close()
            elif how[0] == 'garbage':
                with open(db, 'wb') as f:
                    f.write(bytes((i * 7919) % 251 for i in range(65536)))
            elif how[0] == 'empty':
                open(db, 'wb').close()
            elif how[0] == 'directory':
                os.remove(db)
                os.mkdir(db)
            elif how[0] == 'delete':
                os.remove(db)
            else:
                sys.exit('unknown db recipe ' + value)
        elif key == 'work' and value == 'file':
            shutil.rmtree(os.path.join(sandbox, 'work'))
            with open(os.path.join(sandbox, 'work'), 'w') as f:
                f.write('not a folder\n')
        else:
            sys.exit('unknown recipe line ' + line)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--campaign', required=True)
    ap.add_argument('--source', required=True)
    ap.add_argument('--sandbox', required=True)
    ap.add_argument('--case', required=True, help='the case file, relative to tests/badinput')
    ap.add_argument('--exit', type=int, required=True)
    ap.add_argument('--args', required=True)
    ap.add_argument('--expect', default='')
    a = ap.parse_args()

    sandbox = os.path.abspath(a.sandbox)
    shutil.rmtree(sandbox, ignore_errors=True)
    os.makedirs(os.path.join(sandbox, 'work', 'beds'))
    os.makedirs(os.path.join(sandbox, 'work', 'runs'))
    with open(os.path.join(sandbox, 'work', 'note.txt'), 'w') as f:
        f.write('a work dir that must not change\n')
    db = os.path.join(sandbox, 'campaign.db')
    shutil.copyfile(os.path.join(a.source, 'results', 'campaign.db'), db)
    source_case = os.path.join(a.source, 'tests', 'badinput', a.case)
    case = os.path.join(sandbox, os.path.basename(a.case))
    shutil.copyfile(source_case, case)
    if case.endswith('.case'):
        prepare(case, sandbox, db)

    def fill(text):
        return (text.replace('{semicolon}', ';').replace('{case}', case).replace('{db}', db).replace('{work}', os.path.join(sandbox, 'work'))
                .replace('{sandbox}', sandbox).replace('{source}', a.source))

    before = snapshot(sandbox)
    argv = [a.campaign] + [fill(x) for x in shlex.split(a.args)]
    env = dict(os.environ, OMP_WAIT_POLICY='PASSIVE')
    done = subprocess.run(argv, cwd=sandbox, env=env, capture_output=True, text=True, errors='replace', timeout=120)
    output = done.stdout + done.stderr
    after = snapshot(sandbox)

    failures = []
    if done.returncode != a.exit:
        failures.append('exit code %d, expected %d' % (done.returncode, a.exit))
    for wanted in filter(None, (fill(x.strip()) for x in a.expect.split(' && '))):
        if wanted not in output:
            failures.append('the output does not say %r' % wanted)
    for path in sorted(set(before) | set(after)):
        if before.get(path) != after.get(path):
            what = 'appeared' if path not in before else 'disappeared' if path not in after else 'changed'
            failures.append('%s %s' % (path, what))
    print('$ ' + ' '.join(shlex.quote(x) for x in argv))
    print(output)
    if failures:
        print('FAILED: ' + '; '.join(failures))
        return 1
    print('refused as expected (exit %d), nothing changed' % a.exit)
    return 0


if __name__ == '__main__':
    sys.exit(main())
