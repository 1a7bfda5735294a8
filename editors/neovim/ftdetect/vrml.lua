-- VRML97 (.wrl) and X3D classic (.x3dv) scenes get the filetype `vrml`. Neovim already knows
-- .wrl; `setfiletype` leaves a filetype that is already set alone.
vim.cmd([[
  augroup wrlc_ftdetect
    autocmd!
    autocmd BufNewFile,BufRead *.wrl,*.x3dv setfiletype vrml
  augroup END
]])
