"""docs/cli.md is granlab's --help, command by command. With --write it regenerates the page;
without, it checks the page against the binary's current --help (ctest cli_reference).
    cli_reference.py BUILD_DIR DOCS_CLI_MD [--write]"""
import subprocess
import sys

build, page = sys.argv[1], sys.argv[2]
write = "--write" in sys.argv
granlab = f"{build}/client/granlab"
commands = [[], ["submit"], ["fc"], ["jobs"], ["show"], ["watch"], ["wait"], ["cancel"], ["result"],
            ["series"], ["frames"], ["movie"], ["plot"], ["reproduce"], ["server", "status"], ["server", "backup"], ["server", "audit"], ["prune"], ["help"], ["analyze", "fc"], ["analyze", "exponent"],
            ["analyze", "scaling"], ["analyze", "hysteresis"], ["scene", "check"], ["presets"], ["version"]]


def help_text(cmd):
    p = subprocess.run([granlab, *cmd, "--help"], capture_output=True, text=True)
    # CLI11 prints argv[0] in the usage line: the page says `granlab` wherever the build is.
    return p.stdout.strip().replace(granlab, "granlab")


parts = ["# granlab command reference", "",
         "Generated from `granlab ... --help` by `tests/cli/cli_reference.py BUILD docs/cli.md --write`;",
         "ctest `cli_reference` fails when this page and the binary disagree. Exit codes:",
         "`granlab help exit-codes`. Conventions: data on stdout, messages and progress on stderr,",
         "`--json` prints the API's JSON, `--server` > `GRANLAB_SERVER` > `~/.config/granlab/config.json`",
         "> `http://127.0.0.1:8765`.", ""]
for cmd in commands:
    parts += [f"## `{' '.join(['granlab', *cmd])}`", "", "```", help_text(cmd), "```", ""]
text = "\n".join(parts)
if write:
    open(page, "w").write(text)
    print(f"wrote {page}")
    sys.exit(0)
have = open(page).read()
if have != text:
    print(f"{page} differs from granlab --help; regenerate: tests/cli/cli_reference.py {build} {page} --write")
    sys.exit(1)
print(f"{page} matches granlab --help ({len(commands)} commands)")
