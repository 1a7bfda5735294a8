" wrlc's language server (`wrlc lsp`) as an ALE linter for VRML97 and X3D classic scenes
" (filetype vrml): diagnostics as you type, and ALE's LSP commands (:ALEHover,
" :ALEGoToDefinition, :ALEFindReferences, :ALERename, :ALECodeAction, completion).

" The wrlc binary: a name on the PATH or a full path.
call ale#Set('vrml_wrlc_executable', 'wrlc')
" The `wrlc` settings (tolerance, posBits, lossless, decoders, strict, ...), sent to the
" server with workspace/didChangeConfiguration; unset ones keep `wrlc encode`'s defaults.
call ale#Set('vrml_wrlc_config', {})

" The directory holding the nearest .git above the file, else the file's own directory.
function! ale_linters#vrml#wrlc#GetProjectRoot(buffer) abort
    let l:git = ale#path#FindNearestDirectory(a:buffer, '.git')

    if !empty(l:git)
        return fnamemodify(l:git, ':h:h')
    endif

    return expand('#' . a:buffer . ':p:h')
endfunction

call ale#linter#Define('vrml', {
\   'name': 'wrlc',
\   'lsp': 'stdio',
\   'executable': {b -> ale#Var(b, 'vrml_wrlc_executable')},
\   'command': '%e lsp',
\   'project_root': function('ale_linters#vrml#wrlc#GetProjectRoot'),
\   'lsp_config': {b -> {'wrlc': ale#Var(b, 'vrml_wrlc_config')}},
\})
