# bad input: no scene
study: bad_missing
description: nothing to run
