"""Trial records: what one trial was (``records``) and the thread that stores them off the
loop, in order (``writer``)."""
