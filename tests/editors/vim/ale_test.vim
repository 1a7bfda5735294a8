" wrlc's ALE linter (editors/vim) and `wrlc lsp` in Vim with ALE, headless.
"
" Run by server/cli/tests/editor_vim.rs as
"   vim -N -u NONE -i NONE -n -es -S ale_test.vim
" with these environment variables:
"   WRLC    the wrlc binary
"   ALE     ALE's directory (Debian's vim-ale: /usr/share/vim-ale)
"   SCENE   a copy of samples/sample.wrl with one mistake: the field `speed' misspelled `sped'
"   RESULT  the file the results are written to: one line per check, then "N passed, N failed"
" Exits with 1 when any check failed.
"
" Every wait polls with a generous timeout; no check depends on how long anything takes.

let s:passed = 0
let s:failed = 0
let s:lines = []

function! s:Check(ok, what, ...) abort
    if a:ok
        let s:passed += 1
        call add(s:lines, 'ok: ' . a:what)
    else
        let s:failed += 1
        call add(s:lines, 'FAILED: ' . a:what . (a:0 ? ': ' . string(a:1) : ''))
    endif
endfunction

function! s:Finish() abort
    call add(s:lines, printf('%d passed, %d failed', s:passed, s:failed))
    call writefile(s:lines, $RESULT)
    if s:failed == 0
        qall!
    endif
    cquit!
endfunction

" Polls Predicate (a funcref) until it returns true or `seconds` pass; returns its last value.
function! s:Wait(Predicate, seconds) abort
    let l:start = reltime()
    let l:value = a:Predicate()
    while !l:value && reltimefloat(reltime(l:start)) < a:seconds
        sleep 50m
        let l:value = a:Predicate()
    endwhile
    return l:value
endfunction

" ALE's problems for the buffer, as :lopen would list them.
function! s:Problems() abort
    return get(get(g:ale_buffer_info, bufnr(''), {}), 'loclist', [])
endfunction

function! s:Count(needle) abort
    return count(join(getline(1, '$'), "\n"), a:needle)
endfunction

try
    let s:here = expand('<sfile>:p:h')
    call s:Check(has('job') && has('channel') && has('timers'), 'Vim has jobs, channels and timers')
    execute 'set runtimepath^=' . fnameescape($ALE)
    execute 'set runtimepath^=' . fnameescape(s:here . '/../../../editors/vim')
    filetype plugin on
    syntax on
    runtime plugin/ale.vim
    let g:ale_vrml_wrlc_executable = $WRLC
    let g:ale_linters = {'vrml': ['wrlc']}
    " Headless: no signs or echo, and the buffer's problems as soon as the server sends them.
    let g:ale_set_signs = 0
    let g:ale_echo_cursor = 0
    let g:ale_lint_delay = 0
    " A setting the server gets with workspace/didChangeConfiguration, and whose effect shows:
    " the coded nodes' declarations become EXTERNPROTOs naming this file.
    let g:ale_vrml_wrlc_config = {'decoders': 'extern:wrlc-decoders.wrl'}

    execute 'edit ' . fnameescape($SCENE)
    call s:Check(&filetype is# 'vrml', 'the scene has the filetype vrml', &filetype)
    call s:Check(&commentstring is# '# %s', 'comments start with #', &commentstring)
    call s:Check(map(ale#linter#Get('vrml'), 'v:val.name') == ['wrlc'], 'the wrlc linter is defined', ale#linter#Get('vrml'))
    ALELint

    " The one mistake, reported by the server through ALE: its line, column, code and message.
    let s:line = search('sped 2', 'nw')
    let s:found = s:Wait({-> len(s:Problems()) > 0}, 20)
    let s:problems = s:Problems()
    call s:Check(len(s:problems) == 1, 'one problem', s:problems)
    if len(s:problems) > 0
        let s:p = s:problems[0]
        call s:Check(s:p.lnum == s:line && s:p.col == 3, 'on the misspelled field', [s:line, s:p])
        call s:Check(s:p.type is# 'E', 'it is an error', s:p.type)
        call s:Check(get(s:p, 'code', '') is# 'unknown-field', 'its code is unknown-field', s:p)
        call s:Check(stridx(s:p.text, "NavigationInfo has no field 'sped'; did you mean 'speed'?") >= 0, 'with the server''s message', s:p.text)
        call s:Check(get(s:p, 'linter_name', '') is# 'wrlc', 'from the wrlc linter', s:p)
    endif

    " The encode code action on the first IndexedFaceSet, picked from ALE's numbered list as a
    " user would type its number (ALE asks through ale#util#Input, which its own tests replace).
    let s:offered = []
    let s:pick = 'Encode IndexedFaceSet'
    function! ale#util#Input(message, value, ...) abort
        let s:offered = map(filter(split(a:message, "\n"), 'v:val =~# ''^\d\+) '''), 'substitute(v:val, ''^\d\+) '', "", "")')
        return string(index(s:offered, s:pick) + 1)
    endfunction
    call cursor(search('geometry IndexedFaceSet', 'nw'), 1)
    call search('IndexedFaceSet', '', line('.'))
    let s:plain = s:Count('geometry IndexedFaceSet {')
    ALECodeAction
    call s:Wait({-> s:Count('CodedIndexedFaceSet {') > 0}, 20)
    call s:Check(index(s:offered, 'Encode IndexedFaceSet') >= 0 && index(s:offered, 'Encode all') >= 0, 'Encode IndexedFaceSet and Encode all are offered', s:offered)
    call s:Check(s:Count('CodedIndexedFaceSet {') == 1, 'the buffer has one coded mesh', s:Count('CodedIndexedFaceSet {'))
    call s:Check(s:Count('EXTERNPROTO CodedIndexedFaceSet') == 1 && s:Count('"wrlc-decoders.wrl#CodedIndexedFaceSet"') == 1, 'and its declaration, an EXTERNPROTO as the decoders setting asks')
    call s:Check(s:Count('geometry IndexedFaceSet {') == s:plain - 1, 'the other meshes stay plain', s:plain)
    call s:Check(getline(1) is# '#VRML V2.0 utf8', 'the header stays first', getline(1))

    " ALE sends the change; the mistake is reported again, further down.
    let s:line = search('sped 2', 'nw')
    call s:Check(s:line > 14, 'the mistake moved down', s:line)
    ALELint
    call s:Check(s:Wait({-> len(s:Problems()) == 1 && s:Problems()[0].lnum == s:line}, 20), 'after the edit, the problem follows the mistake', s:Problems())

    " The quick fix, picked the same way; then the server reports no problem.
    let s:pick = "Change to 'speed'"
    call cursor(s:line, 3)
    ALECodeAction
    call s:Wait({-> s:Count('sped 2') == 0}, 20)
    call s:Check(index(s:offered, "Change to 'speed'") >= 0, 'the quick fix is offered', s:offered)
    call s:Check(getline(s:line) is# '  speed 2', 'the quick fix renames the field', getline(s:line))
    ALELint
    call s:Check(s:Wait({-> empty(s:Problems())}, 20), 'no problem is left', s:Problems())
    write
catch
    call s:Check(0, 'the test ran to its end', v:exception . ' at ' . v:throwpoint)
endtry
call s:Finish()
