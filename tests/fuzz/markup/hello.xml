<!-- Lip sync from a forced alignment: the phone tier of a TextGrid as
     Montreal Forced Aligner writes it (ARPAbet labels), from 0.5 s. Add
     audio="take.wav" to play the recording with it in `mien speak`. -->
<PHONEME time="0.5" textgrid="hello.TextGrid"/>
