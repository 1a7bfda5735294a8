" VRML97 (.wrl) and X3D classic (.x3dv) scenes get the filetype vrml. Vim knows .wrl already;
" `setfiletype` leaves a filetype that is set alone.
autocmd BufNewFile,BufRead *.wrl,*.x3dv setfiletype vrml
