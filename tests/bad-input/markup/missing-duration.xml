<CONVSIGNAL time="0.5" type="nod"/>
