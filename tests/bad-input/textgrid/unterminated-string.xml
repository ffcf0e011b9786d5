<PHONEME time="0.5" textgrid="unterminated-string.TextGrid"/>
