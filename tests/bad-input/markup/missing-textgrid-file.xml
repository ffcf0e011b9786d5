<PHONEME time="0" textgrid="take-01.TextGrid"/>
