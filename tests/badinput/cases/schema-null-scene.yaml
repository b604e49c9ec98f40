# bad input: a null scene
study: bad_null
scene: ~
