<PHONEME time="0.5" textgrid="decimal-comma.TextGrid"/>
