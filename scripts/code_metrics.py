#!/usr/bin/env python3
"""Code-shape figures of the tree: the largest files, the longest functions,
and the study-kind names compared outside the kind registry.

Usage:
  scripts/code_metrics.py [--top N] [ROOT]          the figures
  scripts/code_metrics.py --check --max-file-lines 600 --max-function-lines 80 [ROOT]
                                                    each file or function over a limit
                                                    (file:line name length); exit 1 if any
  scripts/code_metrics.py --self-test               the finder on small known sources

Every C++ file (.cc, .h) outside tests/ is read: src, optim, identify, runner,
apps, python, mpi, bench, fuzz.

A function is counted from the line of its name (where its parameter list's
parenthesis opens) to its closing brace, so a signature spread over several
lines, default arguments included, counts whole. Comments, string and
character literals (raw strings too) and preprocessor lines are blanked first.
Each `{` outside a function is classified by the declaration text before it:
a namespace, class, struct, union or enum opens a scope; a name followed by a
balanced parameter list (and qualifiers or a constructor's initializer list)
opens a function; anything else (an initializer, a lambda assigned at
namespace scope) is neither. Lambdas and nested blocks count as part of their
function. This is a reading aid, not a parser.
"""
import argparse
import os
import re
import sys
import tempfile

SOURCE_DIRS = ["src", "optim", "identify", "runner", "apps", "python", "mpi", "bench", "fuzz"]
KIND_NAMES = ["evaluate", "reproduce", "optimize", "sweep", "pareto", "identify"]
# Where a kind's name may be spelled: the kind's own file and the registry.
KIND_HOMES = re.compile(r"runner/(kinds/|study/study_kind\.cc)")
# Words whose parenthesis is not a parameter list.
NOT_NAMES = {
    "decltype", "alignas", "__attribute__", "noexcept", "sizeof", "alignof", "requires",
    "__declspec", "explicit",
}
CONTROL = {"if", "for", "while", "switch", "catch", "return", "else", "do", "throw", "case"}
SCOPE_HEAD = re.compile(r"(inline\s+)?namespace\b|extern\s*\"\"\s*$")
CLASS_HEAD = re.compile(r"(typedef\s+)?(class|struct|union|enum)\b")
QUALIFIED_NAME = re.compile(r"((?:[A-Za-z_]\w*(?:\s*<[^()]*?>)?\s*::\s*)*~?[A-Za-z_]\w*)\s*$")


def source_files(root):
    for top in SOURCE_DIRS:
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if name.endswith((".cc", ".h")):
                    yield os.path.join(folder, name)


def _skip_line(text, i, keep):
    """Index of the line break ending the line at i (backslash continuations
    followed); the line breaks passed are appended to `keep`."""
    n = len(text)
    while i < n and text[i] != "\n":
        if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
            keep.append("\n")
            i += 1
        i += 1
    return i


def code_text(text):
    """The text with comments, literals and preprocessor lines blanked; line
    breaks are kept, so line numbers stay those of the file."""
    out, i, n, line_start = [], 0, len(text), True
    while i < n:
        c = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if c == "\n":
            out.append(c)
            line_start, i = True, i + 1
            continue
        if line_start and c == "#":
            i = _skip_line(text, i, out)
            continue
        if not c.isspace():
            line_start = False
        if c == "/" and nxt == "/":
            i = _skip_line(text, i, out)
        elif c == "/" and nxt == "*":
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append("\n" * text.count("\n", i, end))
            i = end
        elif c == "R" and nxt == '"' and not (i > 0 and (text[i - 1].isalnum() and
                                                         text[i - 1] not in "uUL8")):
            open_paren = text.find("(", i + 2)
            delimiter = text[i + 2:open_paren]
            end = text.find(")" + delimiter + '"', open_paren)
            end = n if end < 0 else end + len(delimiter) + 2
            out.append('""' + "\n" * text.count("\n", i, end))
            i = end
        elif c == '"' or (c == "'" and not _digit_separator(text, i)):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j if j >= n or text[j] == "\n" else j + 1  # unclosed: the line ends it
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _digit_separator(text, i):
    """True when the quote at i separates digits (1'000), not a char literal."""
    j = i - 1
    if j < 0 or not (text[j].isalnum() or text[j] == "_"):
        return False
    # u8'x', u'x', U'x', L'x': a literal's prefix, not a number's digits.
    start = j
    while start > 0 and (text[start - 1].isalnum() or text[start - 1] == "_"):
        start -= 1
    return text[start:j + 1] not in ("u8", "u", "U", "L")


def _blank(text, pattern):
    return pattern.sub(lambda m: " " * len(m.group(0)), text)


ATTRIBUTE = re.compile(r"\[\[.*?\]\]", re.S)
ACCESS = re.compile(r"^(\s*(public|private|protected)\s*:(?!:))+")


def _strip_template_prefix(t):
    """The head with leading `template <...>` clauses blanked (same length)."""
    while True:
        m = re.match(r"\s*template\s*<", t)
        if not m:
            return t
        depth, j = 1, m.end()
        while j < len(t) and depth:
            depth += {"<": 1, ">": -1}.get(t[j], 0)
            j += 1
        t = " " * j + t[j:]


def _matching_paren(t, open_index):
    depth = 0
    for j in range(open_index, len(t)):
        depth += {"(": 1, ")": -1}.get(t[j], 0)
        if depth == 0:
            return j
    return -1


def _name_paren(t):
    """(start of the function's name, index of its parameter list's paren),
    or None when the head names no function."""
    op = re.search(r"\boperator\b", t)
    if op:
        rest = re.match(r"\s*(\(\s*\)|[^(]*)", t[op.end():])
        paren = op.end() + rest.end()
        if paren < len(t) and t[paren] == "(":
            name = QUALIFIED_NAME.search(t[:op.start()] + "operator")
            return name.start(1), paren
        return None
    i = 0
    while i < len(t):
        if t[i] == "(":
            m = QUALIFIED_NAME.search(t[:i])
            if m and m.group(1).split("::")[-1].strip() in NOT_NAMES:
                close = _matching_paren(t, i)
                if close < 0:
                    return None
                i = close + 1
                continue
            return (m.start(1), i) if m else None
        i += 1
    return None


def classify(t):
    """What the `{` after declaration head `t` opens: ("scope",), ("other",),
    ("inner",) (a brace inside the head itself: a default argument or a
    member's brace initializer), or ("function", name, index of the name)."""
    t = _strip_template_prefix(_blank(_blank(t, ATTRIBUTE), ACCESS))
    stripped = t.strip()
    if t.count("(") > t.count(")"):
        return ("inner",)
    if SCOPE_HEAD.match(stripped):
        return ("scope",)
    found = _name_paren(t)
    if CLASS_HEAD.match(stripped) and found is None:
        return ("scope",)
    if found is None:
        return ("other",)
    name_start, paren = found
    name = re.sub(r"\s+", "", t[name_start:paren])
    prefix = t[:name_start]
    if name in CONTROL or "=" in prefix or "[" in prefix:
        return ("other",)
    suffix = t[_matching_paren(t, paren) + 1:]
    if re.search(r"(?<!:):(?!:)", suffix) and re.search(r"[\w>]\s*$", suffix):
        return ("inner",)  # a member's brace initializer: `: a_{1} {`
    return ("function", name, name_start)


def functions_in(text):
    """(name, first line, length) of each function definition in C++ text."""
    found, stack, head = [], [], []  # head: (char, line) since the last ; { or }
    current = None  # (name, line, stack depth) of the open outermost function
    for number, line in enumerate(code_text(text).split("\n"), 1):
        for c in line:
            inner = bool(stack) and stack[-1] == "inner"
            if c == "{":
                if inner:
                    kind = ("inner",)
                elif all(k == "scope" for k in stack):
                    kind = classify("".join(ch for ch, _ in head))
                else:
                    kind = ("block",)
                if kind[0] == "function":
                    current = (kind[1], head[kind[2]][1], len(stack))
                stack.append(kind[0])
                if kind[0] == "inner":
                    head.append((c, number))
                else:
                    head = []
            elif c == "}":
                kind = stack.pop() if stack else None
                if kind == "inner":
                    head.append((c, number))
                    continue
                if kind == "function" and current and len(stack) == current[2]:
                    found.append((current[0], current[1], number - current[1] + 1))
                    current = None
                head = []
            elif c == ";" and not inner:
                head = []
            else:
                head.append((c, number))
        head.append(("\n", number))
    return found


def functions(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return functions_in(f.read())


def kind_comparisons(path, rel):
    if KIND_HOMES.search(rel):
        return []
    hits = []
    names = "|".join(KIND_NAMES)
    pattern = re.compile(r'(==|!=)\s*"(%s)"|"(%s)"\s*(==|!=)' % (names, names))
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            if pattern.search(line.split("//", 1)[0]):
                hits.append((rel, number, line.strip()))
    return hits


def measure(root):
    """(file sizes, function lengths, kind-name comparisons) of the tree."""
    sizes, longest, comparisons = [], [], []
    for path in source_files(root):
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        sizes.append((text.count("\n") + (0 if text.endswith("\n") or not text else 1), rel))
        longest += [(length, rel, name, line) for name, line, length in functions_in(text)]
        comparisons += kind_comparisons(path, rel)
    return sizes, longest, comparisons


def report(root, top):
    sizes, longest, comparisons = measure(root)
    print("largest files:")
    for count, rel in sorted(sizes, reverse=True)[:top]:
        print("  %5d  %s" % (count, rel))
    print("largest files in runner/:")
    for count, rel in sorted((s for s in sizes if s[1].startswith("runner/")), reverse=True)[:top]:
        print("  %5d  %s" % (count, rel))
    print("longest functions:")
    for length, rel, name, line in sorted(longest, reverse=True)[:top]:
        print("  %5d  %s:%d %s" % (length, rel, line, name))
    print("study-kind names compared outside the registry: %d" % len(comparisons))
    for rel, number, text in comparisons:
        print("  %s:%d %s" % (rel, number, text))
    return 0


def violations(root, max_file_lines, max_function_lines):
    sizes, longest, _ = measure(root)
    found = ["%s:1 (file) %d lines" % (rel, count)
             for count, rel in sorted(sizes, key=lambda s: s[1]) if count > max_file_lines]
    found += ["%s:%d %s %d lines" % (rel, line, name, length)
              for length, rel, name, line in sorted(longest, key=lambda f: (f[1], f[3]))
              if length > max_function_lines]
    return found


def check(root, max_file_lines, max_function_lines):
    found = violations(root, max_file_lines, max_function_lines)
    for v in found:
        print(v)
    print("code shape: %d over %d lines a file or %d lines a function" %
          (len(found), max_file_lines, max_function_lines))
    return 1 if found else 0


# --self-test: sources whose functions are known, each (text, expected).
SELF_TEST_CASES = [
    # A signature over several lines whose last line holds a default argument.
    ("bool F(const std::vector<double>& a,\n"
     "       std::vector<double>* values = nullptr) {\n"
     "  return true;\n"
     "}\n",
     [("F", 1, 4)]),
    # Member functions, a qualified name, a const one defined in its class.
    ("namespace a {\n"
     "class C {\n"
     " public:\n"
     "  int G() const {\n"
     "    return 1;\n"
     "  }\n"
     "};\n"
     "int C::H(int x)\n"
     "    const {\n"
     "  return x;\n"
     "}\n"
     "}  // namespace a\n",
     [("G", 4, 3), ("C::H", 8, 4)]),
    # Braces in comments, strings, a raw string, a char literal and a macro;
    # a lambda and a nested block are part of their function.
    ('#define OPEN {\n'
     'void F() {  // {\n'
     '  const char* s = "{";\n'
     '  const char* r = R"js(function() {\n'
     '    }})js";\n'
     "  char c = '{';\n"
     "  auto g = [&](int k) {\n"
     "    if (k) {\n"
     "      return 1;\n"
     "    }\n"
     "    return 0;\n"
     "  };\n"
     "  /* } */\n"
     "}\n",
     [("F", 2, 13)]),
    # A constructor whose initializer list holds a lambda and brace
    # initializers; a template function; an operator; a lambda assigned at
    # namespace scope (no name of its own) and a brace initializer.
    ("Model::Model()\n"
     "    : Base([] {\n"
     "        return 1;\n"
     "      }()),\n"
     "      x_{1} {}\n"
     "template <typename Pick>\n"
     "void Add(Pick pick,\n"
     "         int n = {}) {\n"
     "  pick(n);\n"
     "}\n"
     "bool operator()(int a) const {\n"
     "  return a;\n"
     "}\n"
     "const auto kLambda = [](int a) {\n"
     "  return a;\n"
     "};\n"
     "const int kTable[] = {1, 2,\n"
     "                      3};\n"
     "int Digits() { return 1'000'000; }\n",
     [("Model::Model", 1, 5), ("Add", 7, 4), ("operator()", 11, 3), ("Digits", 19, 1)]),
    # A C linkage block is a scope; a function declared extern "C" is a function.
    ('extern "C" {\n'
     "int A() { return 0; }\n"
     "}\n"
     'extern "C" int B(const char* text,\n'
     "                 int size) {\n"
     "  return size;\n"
     "}\n",
     [("A", 2, 1), ("B", 4, 4)]),
]


def self_test():
    failures = 0
    for number, (text, expected) in enumerate(SELF_TEST_CASES, 1):
        got = functions_in(text)
        if got != expected:
            failures += 1
            print("self-test case %d: expected %s, found %s" % (number, expected, got))
    # The check mode on a small tree: a long file and a long function are
    # listed (exit 1); within the limits nothing is (exit 0).
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "src"))
        with open(os.path.join(root, "src", "long.cc"), "w") as f:
            f.write("int Long(int a,\n         int b = 0) {\n" + "  a += b;\n" * 10 + "  return a;\n}\n")
        listed = violations(root, 10, 5)
        if listed != ["src/long.cc:1 (file) 14 lines", "src/long.cc:1 Long 14 lines"]:
            failures += 1
            print("self-test check: found %s" % listed)
        if violations(root, 14, 14):
            failures += 1
            print("self-test check: a file within its limits is listed")
    print("code_metrics self-test: %s" % ("passed" if not failures else "%d failed" % failures))
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", nargs="?", default=".")
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("--check", action="store_true",
                        help="list each file or function over the limits; exit 1 if any")
    parser.add_argument("--max-file-lines", type=int, default=600)
    parser.add_argument("--max-function-lines", type=int, default=80)
    parser.add_argument("--self-test", action="store_true",
                        help="run the function finder on known sources")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if args.check:
        return check(args.root, args.max_file_lines, args.max_function_lines)
    return report(args.root, args.top)


if __name__ == "__main__":
    sys.exit(main())
