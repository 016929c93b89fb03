#!/usr/bin/env bash
# Builds the user guide (book/) with a pinned mdbook, installed from crates.io into a cache
# outside the clone on first use. Warnings fail the build.
set -euo pipefail
cd "$(dirname "$0")/.."

MDBOOK_VERSION=0.5.4
MDBOOK_ROOT="${HANDRIG_MDBOOK_ROOT:-$HOME/.cache/handrig-ci/mdbook-$MDBOOK_VERSION}"
MDBOOK="$MDBOOK_ROOT/bin/mdbook"
if ! "$MDBOOK" --version 2>/dev/null | grep -q "v$MDBOOK_VERSION"; then
    # The serve and watch features (a web server, a file watcher) are not needed to build.
    cargo install mdbook --locked --version "$MDBOOK_VERSION" --root "$MDBOOK_ROOT" \
        --no-default-features --features search --quiet
fi

log="${TMPDIR:-/tmp}/handrig-mdbook-$$.log"
trap 'rm -f "$log"' EXIT
"$MDBOOK" build book 2>&1 | tee "$log"
# mdbook reports a missing chapter or a broken link as a warning but still exits 0.
if grep -E "WARN|ERROR" "$log" > /dev/null; then
    echo "book/build.sh: mdbook printed warnings (above)" >&2
    exit 1
fi

# Every relative link resolves: in the Markdown as GitHub shows it (README.md and book/src), and
# in the HTML mdbook wrote, down to the anchor (#section) of a page.
python3 - <<'PY'
import html.parser, os, re, sys
from urllib.parse import unquote

bad = []
md = ["README.md"] + sorted(
    os.path.join(d, f) for d, _, fs in os.walk("book/src") for f in fs if f.endswith(".md"))
link = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
for path in md:
    text = re.sub(r"```.*?```", "", open(path, encoding="utf-8").read(), flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)  # nor inside inline code
    for target in link.findall(text):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue
        file = os.path.normpath(os.path.join(os.path.dirname(path), target.split("#", 1)[0]))
        if not os.path.exists(file):
            bad.append(f"{path}: {target}")

class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.refs = set(), []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        for key in ("href", "src"):
            if a.get(key) and tag in ("a", "img"):
                self.refs.append(a[key])

out = "book/book"
pages = {}
for d, _, fs in os.walk(out):
    for f in fs:
        if f.endswith(".html"):
            p = Page()
            p.feed(open(os.path.join(d, f), encoding="utf-8").read())
            pages[os.path.normpath(os.path.join(d, f))] = p
for path, page in pages.items():
    if os.path.basename(path) in ("print.html", "404.html", "toc.html"):
        continue
    for ref in page.refs:
        if re.match(r"^[a-z]+:", ref) or ref.startswith("//"):
            continue
        file, _, anchor = unquote(ref).partition("#")
        target = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
        if not os.path.exists(target):
            bad.append(f"{path}: {ref} (no such file)")
        elif anchor and target in pages and anchor not in pages[target].ids:
            bad.append(f"{path}: {ref} (no such section)")
if bad:
    print("broken links:\n  " + "\n  ".join(bad), file=sys.stderr)
    sys.exit(1)
print(f"links: every relative link resolves ({len(md)} Markdown files, {len(pages)} HTML pages)")
PY
