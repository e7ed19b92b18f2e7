#!/usr/bin/python3
# Usage: scripts/function_lengths.py FILE... (TOP=N lists the N longest; default 15), e.g.
#   scripts/function_lengths.py $(git ls-files app | grep pp$)
# Function lengths (lines from the signature's first line to the closing brace) of the
# C++ files given: definitions at file or namespace scope (class member functions defined
# inside a class body are counted too); brace counting that skips strings, chars, comments
# and preprocessor lines. Lambdas count as part of the function they are in.
import sys, re, os
def strip(line, state):
    out=[]; i=0
    while i < len(line):
        c=line[i]
        if state['block']:
            if line.startswith('*/', i): state['block']=False; i+=2; continue
            i+=1; continue
        if line.startswith('//', i): break
        if line.startswith('/*', i): state['block']=True; i+=2; continue
        if c in '"\'':
            q=c; i+=1
            while i < len(line) and line[i]!=q:
                if line[i]=='\\': i+=1
                i+=1
            i+=1; out.append('""'); continue
        out.append(c); i+=1
    return ''.join(out)
res=[]
for path in sys.argv[1:]:
    state={'block':False}; stack=[]; ctx=''; ctx_line=None; cur=None
    for n,raw in enumerate(open(path).read().split('\n'),1):
        if raw.lstrip().startswith('#'): continue
        for ch in strip(raw,state):
            scope_open = all(k in ('ns','class') for k in stack)
            if ch=='{':
                c=ctx.strip()
                if not scope_open: stack.append('inner')
                elif re.search(r'\bnamespace\b[^()]*$', c) or (c.startswith('extern "') and '(' not in c): stack.append('ns')
                elif re.search(r'\b(class|struct|union)\b[^()]*$', c) and not re.search(r'\)\s*(const)?\s*$', c): stack.append('class')
                elif '(' in c and not re.search(r'\benum\b', c) and '=' not in c.split('(')[0]:
                    stack.append('fn'); cur=(ctx_line or n, re.sub(r'\s+',' ',c.split('(')[0]).split(' ')[-1])
                else: stack.append('inner')
                ctx=''; ctx_line=None
            elif ch=='}':
                k=stack.pop() if stack else None
                if k=='fn' and cur: res.append((n-cur[0]+1,path,cur[0],cur[1])); cur=None
                ctx=''; ctx_line=None
            elif ch==';' and scope_open: ctx=''; ctx_line=None
            elif ch==':' and scope_open and re.search(r'\b(public|private|protected)\s*$', ctx): ctx=''; ctx_line=None
            elif scope_open:
                if ctx_line is None and not ch.isspace(): ctx_line=n
                ctx+=ch
        if all(k in ('ns','class') for k in stack): ctx+=' '
res.sort(key=lambda r:(-r[0],r[1]))
for r in res[:int(os.environ.get('TOP','15'))]: print(f"{r[0]:5d}  {r[1]}:{r[2]}  {r[3]}")
print("functions:",len(res),"| over 100 lines:",sum(1 for r in res if r[0]>100), "| over 80:", sum(1 for r in res if r[0]>80))
