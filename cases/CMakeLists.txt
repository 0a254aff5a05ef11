# cases/: filled below
